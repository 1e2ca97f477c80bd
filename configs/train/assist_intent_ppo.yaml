# The shipped assist policy (agents/policies/assist_intent_ppo/): PPO on
# AssistedIntent-v1 (a heavy device), the human's direction and pace hidden, presets expert, novice
# and fatigued drawn per episode (tremor and distracted are kept for evaluation).
description: "assist policy: PPO on AssistedIntent-v1 (expert, novice, fatigued)"
algorithm: PPO
env:
  id: TeleopGym/AssistedIntent-v1
  config:
    human_presets: [expert, novice, fatigued]
timesteps: 800000
seeds: [0]
n_envs: 1
normalize_reward: true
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
