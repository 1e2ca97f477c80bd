# The shipped operator policy (agents/policies/operator_ppo/): PPO on
# ContourFollowing-v2 (MIF, free space), the agent's hand force drives the master.
description: "operator policy: PPO on ContourFollowing-v2"
algorithm: PPO
env:
  id: TeleopGym/ContourFollowing-v2
  config: {}
timesteps: 600000
seeds: [0]
n_envs: 1
hyperparameters:
  n_steps: 2048
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: {net_arch: [128, 128], log_std_init: -1.0}
eval: {every: 50000, episodes: 5, seed: 100000}
checkpoint_every: 25000
threads: 1
