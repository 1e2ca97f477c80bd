# Not shipped (the shipped operator policy is PPO, agents/policies/operator_ppo/): SAC on
# ContourFollowing-v2 (MIF, free space), the agent's hand force drives the master.
# (PPO with the same budget, configs/train/operator_ppo.yaml, reached 52-60 mm RMS at
# 150k-200k steps and then fell back; SAC's replay of every step suits this precise,
# dense-reward tracking task.)
description: "operator policy: SAC on ContourFollowing-v2"
algorithm: SAC
env:
  id: TeleopGym/ContourFollowing-v2
  config: {}
timesteps: 150000
seeds: [0]
n_envs: 1
hyperparameters:
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: {net_arch: [256, 256]}
eval: {every: 25000, episodes: 5, seed: 100000}
checkpoint_every: 10000
threads: 1
