# Imitation on AssistedGoal-v2's training population (docs/training.md, "Imitation"):
# DAgger with the station oracle as teacher (the goal only at the stations, 0.6 s after
# reaching each, or as soon as the hand's leaky impulse along the trip passes 0.4 N s:
# the impulse rule), the student choosing which station to drive to from the goal
# filter's belief and the station memory (wrapper goal_station_choice). Each round's
# episodes are spread over the five headline cells, all with the training humans; the
# held-out humans are never seen in training. With ensemble: true the three seeds are
# also written as one policy (the mean of their logits) into runs/<name>/ensemble.
#   teleop-gym train configs/train/assist_goal_v2_dagger.yaml --seeds 0,1,2 --jobs 2
description: "assist policy: DAgger station chooser on the training population (AssistedGoal-v2)"
algorithm: DAgger
env:
  id: TeleopGym/AssistedGoal-v2
  config: {operator: {population: train}}
timesteps: 1200000  # 8 rounds of 100 episodes of 1,500 steps
seeds: [0, 1, 2]
hyperparameters:
  action: station
  teacher: station:0.6:impulse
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
ensemble: true  # the seeds' students as one policy too (runs/<name>/ensemble): the shipped one
