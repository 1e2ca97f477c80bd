# DAgger station students of the teacher that waits for the signal, with the signal at
# 0.2 N s of the hand's leaky impulse instead of the station memory's 0.4
# (docs/reports/2026-12-25-fine-tuning.md, "A lead"): as assist_goal_v2_dagger_signal.yaml
# otherwise, at half its budget (4 rounds). A study of 2026-12-25, not a shipped policy.
#   teleop-gym train configs/train/assist_goal_v2_dagger_signal02.yaml --jobs 2
description: "assist policy: DAgger station chooser, a teacher that waits for a 0.2 N s signal (AssistedGoal-v2)"
algorithm: DAgger
env:
  id: TeleopGym/AssistedGoal-v2
  config: {operator: {population: train}}
timesteps: 600000  # 4 rounds of 100 episodes of 1,500 steps
seeds: [8, 9]
hyperparameters:
  action: station
  teacher: station:0.6:impulse:signal:0.2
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
