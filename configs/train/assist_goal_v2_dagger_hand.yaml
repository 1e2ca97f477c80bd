# Imitation on AssistedGoal-v2's training population (docs/training.md, "Imitation"):
# assist_goal_v2_dagger.yaml with the station oracle's other rule, the hand rule (a
# station is ruled out as soon as the hand pushes on from it beyond 1 N, or 0.6 s after
# reaching it), as v1's six students had both. Other seeds than the impulse rule's, so
# that the two runs' round-0 episodes differ. Training humans only.
#   teleop-gym train configs/train/assist_goal_v2_dagger_hand.yaml --seeds 3,4,5 --jobs 2
description: "assist policy: DAgger station chooser, the hand rule (AssistedGoal-v2)"
algorithm: DAgger
env:
  id: TeleopGym/AssistedGoal-v2
  config: {operator: {population: train}}
timesteps: 1200000  # 8 rounds of 100 episodes of 1,500 steps
seeds: [3, 4, 5]
hyperparameters:
  action: station
  teacher: station:0.6:hand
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
ensemble: true  # the seeds' students as one policy too (runs/<name>/ensemble): the shipped one
