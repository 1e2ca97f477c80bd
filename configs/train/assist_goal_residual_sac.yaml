# A second learner for AssistedGoal-v0: SAC on the goal filter's belief, a residual on
# the filter's levers (wrapper goal_belief), off-policy: every step is replayed
# (PPO's residual, assist_goal_residual_ppo.yaml, stayed at the filter's level).
description: "assist policy: residual SAC on AssistedGoal-v0's goal belief"
algorithm: SAC
env:
  id: TeleopGym/AssistedGoal-v0
  config: {}
wrapper: goal_belief
timesteps: 150000
seeds: [0, 1, 2]
n_envs: 1
hyperparameters:
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  train_freq: 4
  gradient_steps: 2
  policy_kwargs: {net_arch: [128, 128], log_std_init: -2.0}
eval: {every: 25000, episodes: 10, seed: 100000}
checkpoint_every: 10000
threads: 1
