# SP-SD+ (bounded torques, joint positions only) inside the teleoperator, tracing
# the groove; the arms get the viscous friction of docs/model.md 6a.
id: TeleopGym/ContourFollowingGroove-v2
config:
  controller: spsd
