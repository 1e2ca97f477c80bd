# Not shipped (the shipped assist policy is PPO, agents/policies/assist_intent_ppo/): SAC on
# AssistedIntent-v1, the human's direction and pace drawn and hidden, presets expert,
# novice and fatigued drawn per episode (tremor and distracted kept for evaluation).
# (PPO, configs/train/assist_intent_ppo.yaml, stayed flat over 150k steps.)
description: "assist policy: SAC on AssistedIntent-v1 (expert, novice, fatigued)"
algorithm: SAC
env:
  id: TeleopGym/AssistedIntent-v1
  config:
    human_presets: [expert, novice, fatigued]
timesteps: 100000
seeds: [0]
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
  policy_kwargs: {net_arch: [128, 128]}
eval: {every: 25000, episodes: 5, seed: 100000}
checkpoint_every: 10000
threads: 1
