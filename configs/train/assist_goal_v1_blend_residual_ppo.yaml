# Reinforcement learning on AssistedGoal-v1 from the field's standard: PPO on the goal
# filter's belief, a residual on goal_blend_assist's levers (wrapper
# goal_blend_residual, docs/training.md). PPO's action head starts near zero, so the
# policy starts as the blend with exploration noise (log_std_init -2: 0.14 per lever).
# Tried on one seed (docs/scoring.md, "AssistedGoal-v1"); not shipped.
description: "assist policy: residual PPO on goal_blend_assist (AssistedGoal-v1)"
algorithm: PPO
env:
  id: TeleopGym/AssistedGoal-v1
  config: {}
wrapper: goal_blend_residual
timesteps: 300000
seeds: [0]
n_envs: 1
normalize_reward: true
hyperparameters:
  n_steps: 2048
  batch_size: 256
  learning_rate: 0.0001
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: {net_arch: [128, 128], log_std_init: -2.0}
eval: {every: 50000, episodes: 10, seed: 100000}
checkpoint_every: 25000
threads: 1
