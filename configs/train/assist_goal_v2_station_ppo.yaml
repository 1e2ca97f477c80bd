# AssistedGoal-v2's learned assist, fine-tuned (docs/training.md, "Fine-tuning"): each of
# the seven DAgger station students of assist_goal_v2_dagger_rules.yaml
# (agents/policies/assist_goal_v2_station_ensemble/members) trained on by PPO on the
# return itself, on the training population only, its value function first
# (value_warmup: the actor frozen for 39 rollouts), then a small step (learning rate
# 3e-5, clip 0.1). The ten rollout envs run the five headline cells, two each. The
# seven fine-tuned students as one (the mean of their logits, runs/<name>/ensemble),
# with the hand-over of the DAgger ensemble. A study of 2026-12-25, not a shipped policy:
# as one they scored 4.0 points below the shipped assist on the training humans'
# selection episodes (docs/reports/2026-12-25-fine-tuning.md).
#   teleop-gym train configs/train/assist_goal_v2_station_ppo.yaml --jobs 2
description: "assist policy: the seven DAgger station students fine-tuned by PPO (AssistedGoal-v2)"
algorithm: PPO
env:
  id: TeleopGym/AssistedGoal-v2
  config: {operator: {population: train}}
wrapper: goal_station_choice
timesteps: 1126400  # 440 rollouts of 10 x 256 steps
value_warmup: 102400  # the updates of the first 39 rollouts (before step 102,400) fit the value alone
seeds: [0, 1, 2, 3, 4, 6, 7]
init:
  0: agents/policies/assist_goal_v2_station_ensemble/members/seed_0/model.zip
  1: agents/policies/assist_goal_v2_station_ensemble/members/seed_1/model.zip
  2: agents/policies/assist_goal_v2_station_ensemble/members/seed_2/model.zip
  3: agents/policies/assist_goal_v2_station_ensemble/members/seed_3/model.zip
  4: agents/policies/assist_goal_v2_station_ensemble/members/seed_4/model.zip
  6: agents/policies/assist_goal_v2_station_ensemble/members/seed_6/model.zip
  7: agents/policies/assist_goal_v2_station_ensemble/members/seed_7/model.zip
n_envs: 10
cells:
  mif: {}
  umif: {controller: umif}
  spsd: {controller: spsd}
  laggy: {operator: {pilot: {type: laggy}}}
  noisy: {operator: {pilot: {type: noisy, probability: 0.3}}}
normalize_reward: true
hyperparameters:
  learning_rate: 3.0e-5
  n_steps: 256
  batch_size: 512
  n_epochs: 4
  clip_range: 0.1
  ent_coef: 0.0
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.03
  vf_coef: 0.5
eval: {every: 256000, episodes: 2, seed: 100000}
checkpoint_every: 102400
threads: 1
ensemble: true
arbitration: {low: 0.5, high: 0.8}
