# A learned assist of AssistedGoal-v0, not shipped (v0 ships agents/policies/legacy/assist_goal_dagger/):
# PPO on the goal filter's belief, a residual on the filter's own levers (wrapper
# goal_belief, docs/training.md). Three seeds; evaluated against every baseline in
# docs/scoring.md.
description: "assist policy: residual PPO on AssistedGoal-v0's goal belief"
algorithm: PPO
env:
  id: TeleopGym/AssistedGoal-v0
  config: {}
wrapper: goal_belief
timesteps: 600000
seeds: [0, 1, 2]
n_envs: 1
normalize_reward: true
hyperparameters:
  n_steps: 2048
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
eval: {every: 50000, episodes: 10, seed: 100000}
checkpoint_every: 25000
threads: 1
