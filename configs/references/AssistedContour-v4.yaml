# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedContour-v4
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/distracted/none/free:
    oracle_variant: pull 1, drive by field
    none: 11620.941162822377
    none_ci95: 131.14354206369813
    oracle: 12038.707116307975
    oracle_ci95: 140.37278504833014
    episodes: 50
    ci95_points:
      none: 31.39
      oracle: 33.6
    none_failures: 0
    selection:
      pull 1, drive by field: 12170.3
      pull 1, drive by force: 12168.1
      pull 0.5, drive by field: 12167.8
      pull 0.5, drive by force: 12163.0
      pull 0, drive by field: 11704.8
      pull 0, drive by force: 11788.6
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: pull 0.5, drive by force
    none: 9595.02613021937
    none_ci95: 269.35206312973304
    oracle: 9561.222148769592
    oracle_ci95: 258.3783119940301
    episodes: 50
    ci95_points:
      none: null
      oracle: null
    none_failures: 0
    selection:
      pull 1, drive by field: 9395.3
      pull 1, drive by force: 9402.1
      pull 0.5, drive by field: 9394.8
      pull 0.5, drive by force: 9404.4
      pull 0, drive by field: 8990.3
      pull 0, drive by force: 9276.2
  mif/expert+novice+fatigued/noisy/free:
    oracle_variant: pull 1, drive by field
    none: 7542.972104252574
    none_ci95: 99.55227352298333
    oracle: 9612.03532646447
    oracle_ci95: 82.11329951287891
    episodes: 50
    ci95_points:
      none: 4.81
      oracle: 3.97
    none_failures: 0
    selection:
      pull 1, drive by field: 9531.6
      pull 1, drive by force: 9497.5
      pull 0.5, drive by field: 9530.0
      pull 0.5, drive by force: 9496.3
      pull 0, drive by field: 8548.9
      pull 0, drive by force: 8935.8
  mif/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 12598.792354248233
    none_ci95: 61.404229663837185
    oracle: 13039.649424764693
    oracle_ci95: 40.04006512679209
    episodes: 50
    ci95_points:
      none: 13.93
      oracle: 9.08
    none_failures: 0
    selection:
      pull 1, drive by field: 12988.2
      pull 1, drive by force: 12985.3
      pull 0.5, drive by field: 12982.7
      pull 0.5, drive by force: 12982.5
      pull 0, drive by field: 12689.8
      pull 0, drive by force: 12687.5
  mif/expert/none/free:
    oracle_variant: pull 1, drive by field
    none: 12383.98672260958
    none_ci95: 18.021900045074148
    oracle: 12943.616917386396
    oracle_ci95: 9.113987857062478
    episodes: 50
    ci95_points:
      none: 3.22
      oracle: 1.63
    none_failures: 0
    selection:
      pull 1, drive by field: 12938.7
      pull 1, drive by force: 12937.6
      pull 0.5, drive by field: 12933.9
      pull 0.5, drive by force: 12937.8
      pull 0, drive by field: 12369.6
      pull 0, drive by force: 12409.5
  mif/fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 12821.500922071938
    none_ci95: 16.330693356080957
    oracle: 13167.790846998847
    oracle_ci95: 3.3244483793744264
    episodes: 50
    ci95_points:
      none: 4.72
      oracle: 0.96
    none_failures: 0
    selection:
      pull 1, drive by field: 13168.3
      pull 1, drive by force: 13167.0
      pull 0.5, drive by field: 13168.1
      pull 0.5, drive by force: 13165.7
      pull 0, drive by field: 12897.6
      pull 0, drive by force: 12957.3
  mif/novice/none/free:
    oracle_variant: pull 1, drive by force
    none: 12548.726788216214
    none_ci95: 57.668911152404796
    oracle: 12969.624207058303
    oracle_ci95: 46.00637657180362
    episodes: 50
    ci95_points:
      none: 13.7
      oracle: 10.93
    none_failures: 0
    selection:
      pull 1, drive by field: 12975.9
      pull 1, drive by force: 12980.9
      pull 0.5, drive by field: 12972.4
      pull 0.5, drive by force: 12976.7
      pull 0, drive by field: 12733.5
      pull 0, drive by force: 12785.3
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by force
    none: 12527.384788639567
    none_ci95: 66.08748617705463
    oracle: 12952.31265646181
    oracle_ci95: 43.764503906483995
    episodes: 50
    ci95_points:
      none: 15.55
      oracle: 10.3
    none_failures: 0
    selection:
      pull 1, drive by field: 12885.4
      pull 1, drive by force: 12888.5
      pull 0.5, drive by field: 12880.5
      pull 0.5, drive by force: 12883.0
      pull 0, drive by field: 12801.4
      pull 0, drive by force: 12844.3
  umif/expert+novice+fatigued/none/free:
    oracle_variant: pull 0, drive by force
    none: 12979.849777307541
    none_ci95: 48.950151830143646
    oracle: 12994.519976210895
    oracle_ci95: 46.831612654240914
    episodes: 50
    ci95_points:
      none: 333.67
      oracle: 319.23
    none_failures: 0
    selection:
      pull 1, drive by field: 12566.5
      pull 1, drive by force: 12609.6
      pull 0.5, drive by field: 12808.1
      pull 0.5, drive by force: 12833.1
      pull 0, drive by field: 12900.3
      pull 0, drive by force: 12933.2
