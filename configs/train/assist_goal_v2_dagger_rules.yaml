# AssistedGoal-v2's learned assist (agents/policies/assist_goal_v2_station_ensemble):
# DAgger station students on the training population only (docs/training.md,
# "Imitation"), each seed taught by one of three rules of the station oracle, the seven
# written as one policy (the mean of their logits) into runs/<name>/ensemble:
# - seeds 0-2, the impulse rule (assist_goal_v2_dagger.yaml: a station is ruled out
#   0.6 s after reaching it, or as soon as the hand's leaky impulse along the trip
#   passes 0.4 N s);
# - seeds 3-4, the hand rule (assist_goal_v2_dagger_hand.yaml: as soon as the hand
#   pushes on beyond 1 N);
# - seeds 6-7, the impulse rule that also waits for the signal
#   (assist_goal_v2_dagger_signal.yaml: it holds at each trip's start until the hand
#   shows the trip's way).
# A seed here is the same run as that seed of its rule's own file. The members and the
# choice of these seven (on the training humans' selection seeds) are in
# docs/reports/2026-12-24-heldout-learners.md.
#   teleop-gym train configs/train/assist_goal_v2_dagger_rules.yaml --jobs 2
description: "assist policy: seven DAgger station choosers of three teacher rules as one (AssistedGoal-v2)"
algorithm: DAgger
env:
  id: TeleopGym/AssistedGoal-v2
  config: {operator: {population: train}}
timesteps: 1200000  # a seed: 8 rounds of 100 episodes of 1,500 steps
seeds: [0, 1, 2, 3, 4, 6, 7]
hyperparameters:
  action: station
  teacher:
    0: station:0.6:impulse
    1: station:0.6:impulse
    2: station:0.6:impulse
    3: station:0.6:hand
    4: station:0.6:hand
    6: station:0.6:impulse:signal
    7: station:0.6:impulse:signal
  episodes_per_round: 100
  epochs: 15
  batch_size: 512
  learning_rate: 0.001
  hidden: [256, 256]
  cells:
    mif: {}
    umif: {controller: umif}
    spsd: {controller: spsd}
    laggy: {operator: {pilot: {type: laggy}}}
    noisy: {operator: {pilot: {type: noisy, probability: 0.3}}}
eval: {every: 1, episodes: 2, seed: 100000}
threads: 1
ensemble: true  # the seven as one policy (runs/<name>/ensemble): the shipped one
# where the seven are unsure (their mean's largest probability below 0.8), the policy
# hands over to the follower, in full below 0.5 (docs/training.md, "The hand-over"):
# the range chosen on the training humans' selection seeds
arbitration: {low: 0.5, high: 0.8}
