# Shared autonomy around obstacles: a slower, shakier scripted operator.
id: TeleopGym/AssistedContour-v1
config:
  world: {type: obstacles}
  operator:
    type: pursuit
    pursuit: {delay: 0.2, tremor: 0.5, max_force: 6.0}
