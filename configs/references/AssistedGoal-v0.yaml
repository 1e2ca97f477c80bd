# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 2
env_id: TeleopGym/AssistedGoal-v0
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: goal time 0.3 s
    none: 378.39584446501425
    none_ci95: 21.857653424193117
    oracle: 1093.164002450088
    oracle_ci95: 67.58133762257025
    episodes: 50
    ci95_points:
      none: 3.06
      oracle: 9.46
    none_failures: 0
    selection:
      goal time 0.2 s: 1129.0
      goal time 0.3 s: 1139.6
      goal time 0.5 s: 1070.7
      goal time 1 s: 1083.2
  mif/expert+novice+fatigued/noisy/free 888a332c:
    oracle_variant: goal time 0.2 s
    none: -28.887068825653596
    none_ci95: 173.12935974576092
    oracle: 1383.1043483318665
    oracle_ci95: 33.19145254910256
    episodes: 50
    ci95_points:
      none: 12.26
      oracle: 2.35
    none_failures: 2
    selection:
      goal time 0.2 s: 1410.2
      goal time 0.3 s: 1387.4
      goal time 0.5 s: 1318.6
      goal time 1 s: 1230.1
  mif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 430.32127729754086
    none_ci95: 31.806827016102268
    oracle: 1646.2147724756067
    oracle_ci95: 48.53766114509712
    episodes: 50
    ci95_points:
      none: 2.62
      oracle: 3.99
    none_failures: 0
    selection:
      goal time 0.2 s: 1606.7
      goal time 0.3 s: 1654.8
      goal time 0.5 s: 1568.3
      goal time 1 s: 1580.3
  mif/expert/none/free:
    oracle_variant: goal time 0.3 s
    none: 482.25420966180866
    none_ci95: 20.745208071363283
    oracle: 1614.9011874860457
    oracle_ci95: 37.938702016245564
    episodes: 50
    ci95_points:
      none: 1.83
      oracle: 3.35
    none_failures: 0
    selection:
      goal time 0.2 s: 1582.7
      goal time 0.3 s: 1587.0
      goal time 0.5 s: 1570.6
      goal time 1 s: 1486.6
  mif/fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 433.43784827182293
    none_ci95: 13.46491008241443
    oracle: 1689.545119548413
    oracle_ci95: 34.97535999843492
    episodes: 50
    ci95_points:
      none: 1.07
      oracle: 2.78
    none_failures: 0
    selection:
      goal time 0.2 s: 1745.3
      goal time 0.3 s: 1747.0
      goal time 0.5 s: 1662.0
      goal time 1 s: 1564.4
  mif/novice/none/free:
    oracle_variant: goal time 0.2 s
    none: 261.4352409638178
    none_ci95: 181.37307623854798
    oracle: 1614.1162763534844
    oracle_ci95: 36.98936208484566
    episodes: 50
    ci95_points:
      none: 13.41
      oracle: 2.73
    none_failures: 2
    selection:
      goal time 0.2 s: 1638.7
      goal time 0.3 s: 1612.2
      goal time 0.5 s: 1623.9
      goal time 1 s: 1461.8
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 123.1311523911055
    none_ci95: 30.294587848393245
    oracle: 1465.5349740820361
    oracle_ci95: 42.80516387477957
    episodes: 50
    ci95_points:
      none: 2.26
      oracle: 3.19
    none_failures: 0
    selection:
      goal time 0.2 s: 1401.0
      goal time 0.3 s: 1461.6
      goal time 0.5 s: 1408.4
      goal time 1 s: 1336.0
  umif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 421.09485287822844
    none_ci95: 31.886051269254857
    oracle: 1652.3195755529732
    oracle_ci95: 39.807117515662426
    episodes: 50
    ci95_points:
      none: 2.59
      oracle: 3.23
    none_failures: 0
    selection:
      goal time 0.2 s: 1654.6
      goal time 0.3 s: 1675.1
      goal time 0.5 s: 1590.6
      goal time 1 s: 1515.2
