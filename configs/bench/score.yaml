# The episode score, version 1 (docs/scoring.md): 100 * exp(-sum_k weight_k * value_k / scale_k)
# for an episode that runs to its time limit; any other end scores failure_score.
# A scale is the value at which its term, at weight 1, costs a factor e.
version: 1
terms:
  contour_error_rms_m: {weight: 1.0, scale: 0.005}        # 5 mm: a novice alone is about there
  coordination_error_rms_m: {weight: 0.5, scale: 0.005}   # master and slave apart
  pace_deviation: {weight: 1.0, scale: 0.25}              # |1 - speed / pace| over the episode
  effort_per_second_N2: {weight: 0.25, scale: 25.0}       # mean |F_H|^2: (5 N)^2 held all along
  chatter_rms_N: {weight: 0.25, scale: 1.0}               # the control force's fast ripple
failure_score: 0.0
