# AssistedGoal-v3's training humans (the populations' version 2) with
# assist_goal_v2_dagger_rules.yaml's recipe: DAgger station students on the training
# population only, each seed taught by one of three rules of the station oracle, the
# seven written as one policy (the mean of their logits) into runs/<name>/ensemble:
# - seeds 0-2, the impulse rule (a station is ruled out 0.6 s after reaching it, or as
#   soon as the hand's leaky impulse along the trip passes 0.4 N s);
# - seeds 3-4, the hand rule (as soon as the hand pushes on beyond 1 N);
# - seeds 6-7, the impulse rule that also waits for the signal.
# Only seeds 0-2 have been run (27 min for seed 0 on a core of its own, 42 min each
# for seeds 1-2 on two cores shared with a leaderboard), and the ensemble of those
# three (docs/reports/2026-12-25-assistedgoal-v3.md, "Students trained on v3"); the
# shipped assist is still v2's seven.
#   teleop-gym train configs/train/assist_goal_v3_dagger_rules.yaml --jobs 2
description: "assist policy: seven DAgger station choosers of three teacher rules as one (AssistedGoal-v3)"
algorithm: DAgger
env:
  id: TeleopGym/AssistedGoal-v3
  config: {operator: {population: train}}
timesteps: 1200000  # a seed: 8 rounds of 100 episodes of 1,500 steps
seeds: [0, 1, 2, 3, 4, 6, 7]
hyperparameters:
  action: station
  teacher:
    0: station:0.6:impulse
    1: station:0.6:impulse
    2: station:0.6:impulse
    3: station:0.6:hand
    4: station:0.6:hand
    6: station:0.6:impulse:signal
    7: station:0.6:impulse:signal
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
ensemble: true
# the hand-over range chosen on v2's training humans, kept
arbitration: {low: 0.5, high: 0.8}
