# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedIntent-v3
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/distracted/none/free:
    oracle_variant: pull 0, drive by field
    none: 11206.814464547004
    none_ci95: 137.8956067769227
    oracle: 12024.89778286527
    oracle_ci95: 137.39964322006762
    episodes: 50
    ci95_points:
      none: 16.86
      oracle: 16.8
    none_failures: 0
    selection:
      pull 1, drive by field: 12046.0
      pull 1, drive by force: 12136.7
      pull 0.5, drive by field: 12045.5
      pull 0.5, drive by force: 12137.0
      pull 0, drive by field: 12155.3
      pull 0, drive by force: 11983.0
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: pull 0.5, drive by field
    none: 10613.627297124824
    none_ci95: 196.86006546215953
    oracle: 11731.58923727909
    oracle_ci95: 224.26443005177717
    episodes: 50
    ci95_points:
      none: 17.61
      oracle: 20.06
    none_failures: 0
    selection:
      pull 1, drive by field: 11539.1
      pull 1, drive by force: 11347.1
      pull 0.5, drive by field: 11540.3
      pull 0.5, drive by force: 11347.4
      pull 0, drive by field: 11289.9
      pull 0, drive by force: 11202.9
  mif/expert+novice+fatigued/noisy/free:
    oracle_variant: pull 0.5, drive by field
    none: 6199.172370168015
    none_ci95: 132.1032386426389
    oracle: 11818.189002758721
    oracle_ci95: 98.03766405950034
    episodes: 50
    ci95_points:
      none: 2.35
      oracle: 1.74
    none_failures: 0
    selection:
      pull 1, drive by field: 11793.7
      pull 1, drive by force: 10864.4
      pull 0.5, drive by field: 11795.4
      pull 0.5, drive by force: 10864.8
      pull 0, drive by field: 11130.0
      pull 0, drive by force: 10163.7
  mif/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 11105.898538316194
    none_ci95: 251.59376777672395
    oracle: 13107.333687533428
    oracle_ci95: 41.32496242764725
    episodes: 50
    ci95_points:
      none: 12.57
      oracle: 2.06
    none_failures: 0
    selection:
      pull 1, drive by field: 13050.5
      pull 1, drive by force: 12804.6
      pull 0.5, drive by field: 13048.9
      pull 0.5, drive by force: 12803.9
      pull 0, drive by field: 12881.2
      pull 0, drive by force: 12565.3
  mif/expert/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 12145.919878296445
    none_ci95: 127.89675184440968
    oracle: 13160.498543800988
    oracle_ci95: 3.1375656199348536
    episodes: 50
    ci95_points:
      none: 12.61
      oracle: 0.31
    none_failures: 0
    selection:
      pull 1, drive by field: 13163.2
      pull 1, drive by force: 12997.9
      pull 0.5, drive by field: 13163.8
      pull 0.5, drive by force: 12998.7
      pull 0, drive by field: 13076.0
      pull 0, drive by force: 12868.8
  mif/fatigued/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 10854.09424537954
    none_ci95: 259.65445350427416
    oracle: 13187.528910780768
    oracle_ci95: 2.4466168151467427
    episodes: 50
    ci95_points:
      none: 11.13
      oracle: 0.1
    none_failures: 0
    selection:
      pull 1, drive by field: 13187.9
      pull 1, drive by force: 12966.5
      pull 0.5, drive by field: 13188.8
      pull 0.5, drive by force: 12965.0
      pull 0, drive by field: 13069.0
      pull 0, drive by force: 12685.9
  mif/novice/none/free:
    oracle_variant: pull 1, drive by field
    none: 11184.998045811346
    none_ci95: 198.13627826385857
    oracle: 12967.339166414728
    oracle_ci95: 50.6922512002794
    episodes: 50
    ci95_points:
      none: 11.12
      oracle: 2.84
    none_failures: 0
    selection:
      pull 1, drive by field: 12966.7
      pull 1, drive by force: 12653.1
      pull 0.5, drive by field: 12966.4
      pull 0.5, drive by force: 12651.2
      pull 0, drive by field: 12740.8
      pull 0, drive by force: 12374.0
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 10791.091883916857
    none_ci95: 254.00711182933384
    oracle: 12879.959481677755
    oracle_ci95: 48.456585480462195
    episodes: 50
    ci95_points:
      none: 12.16
      oracle: 2.32
    none_failures: 0
    selection:
      pull 1, drive by field: 12809.9
      pull 1, drive by force: 12530.8
      pull 0.5, drive by field: 12809.4
      pull 0.5, drive by force: 12527.2
      pull 0, drive by field: 12694.9
      pull 0, drive by force: 12259.1
  umif/expert+novice+fatigued/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 11107.417010236873
    none_ci95: 253.04707723846636
    oracle: 13071.272192835024
    oracle_ci95: 44.029317161840034
    episodes: 50
    ci95_points:
      none: 12.89
      oracle: 2.24
    none_failures: 0
    selection:
      pull 1, drive by field: 13014.4
      pull 1, drive by force: 12780.5
      pull 0.5, drive by field: 13014.9
      pull 0.5, drive by force: 12778.7
      pull 0, drive by field: 12874.8
      pull 0, drive by force: 12568.5
