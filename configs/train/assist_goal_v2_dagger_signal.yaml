# Imitation on AssistedGoal-v2's training population (docs/training.md, "Imitation"):
# assist_goal_v2_dagger.yaml with a teacher that waits for the signal: the station
# oracle with the impulse rule that also holds at each trip's start until the hand's
# leaky impulse shows the trip's way, so that its label turns to "go" where the
# student's inputs do, not at the goal's draw, which no input shows. Training humans
# only. docs/reports/2026-12-24-heldout-learners.md has what it measured.
#   teleop-gym train configs/train/assist_goal_v2_dagger_signal.yaml --seeds 6,7,8 --jobs 2
description: "assist policy: DAgger station chooser, a teacher that waits for the signal (AssistedGoal-v2)"
algorithm: DAgger
env:
  id: TeleopGym/AssistedGoal-v2
  config: {operator: {population: train}}
timesteps: 1200000  # 8 rounds of 100 episodes of 1,500 steps
seeds: [6, 7, 8]
hyperparameters:
  action: station
  teacher: station:0.6:impulse:signal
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
