# The shipped operator policy (agents/policies/operator_ppo/): PPO on
# ContourFollowing-v2 (MIF, free space), the agent's hand force drives the master.
# Without reward normalisation (returns near 10,000) a first run reached 52-60 mm RMS at
# 150k-200k steps and then fell back to 210 mm.
description: "operator policy: PPO on ContourFollowing-v2"
algorithm: PPO
env:
  id: TeleopGym/ContourFollowing-v2
  config: {}
timesteps: 500000
seeds: [0]
n_envs: 1
normalize_reward: true
hyperparameters:
  n_steps: 4096
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0001
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: {net_arch: [128, 128], log_std_init: -1.0}
eval: {every: 50000, episodes: 5, seed: 100000}
checkpoint_every: 25000
threads: 1
