# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedGoal-v0
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: goal time 0.3 s
    none: 378.39584446501425
    none_ci95: 21.857653424193117
    oracle: 1095.988752915966
    oracle_ci95: 67.38061101137058
    selection:
      goal time 0.2 s: 1129.0
      goal time 0.3 s: 1139.6
      goal time 0.5 s: 1070.7
      goal time 1 s: 1083.2
  mif/expert+novice+fatigued/noisy/free 888a332c:
    oracle_variant: goal time 0.2 s
    none: -28.887068825653596
    none_ci95: 173.12935974576092
    oracle: 1370.4028116817221
    oracle_ci95: 33.26469028294227
    selection:
      goal time 0.2 s: 1410.3
      goal time 0.3 s: 1387.5
      goal time 0.5 s: 1330.8
      goal time 1 s: 1226.9
  mif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 430.32127729754086
    none_ci95: 31.806827016102268
    oracle: 1644.079373977729
    oracle_ci95: 48.11949993046204
    selection:
      goal time 0.2 s: 1607.4
      goal time 0.3 s: 1655.8
      goal time 0.5 s: 1568.4
      goal time 1 s: 1589.0
  mif/expert/none/free:
    oracle_variant: goal time 0.3 s
    none: 482.25420966180866
    none_ci95: 20.745208071363283
    oracle: 1614.9011874860457
    oracle_ci95: 37.938702016245564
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
    selection:
      goal time 0.2 s: 1745.3
      goal time 0.3 s: 1747.0
      goal time 0.5 s: 1662.0
      goal time 1 s: 1564.4
  mif/novice/none/free:
    oracle_variant: goal time 0.2 s
    none: 261.4352409638178
    none_ci95: 181.37307623854798
    oracle: 1620.695420947769
    oracle_ci95: 36.52052596361714
    selection:
      goal time 0.2 s: 1642.5
      goal time 0.3 s: 1619.9
      goal time 0.5 s: 1624.8
      goal time 1 s: 1448.4
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 123.1311523911055
    none_ci95: 30.294587848393245
    oracle: 1462.9381990100408
    oracle_ci95: 42.92944432147539
    selection:
      goal time 0.2 s: 1394.5
      goal time 0.3 s: 1464.5
      goal time 0.5 s: 1410.9
      goal time 1 s: 1336.1
  umif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 421.09485287822844
    none_ci95: 31.886051269254857
    oracle: 1653.0878013165589
    oracle_ci95: 39.34140933999294
    selection:
      goal time 0.2 s: 1653.9
      goal time 0.3 s: 1675.1
      goal time 0.5 s: 1589.2
      goal time 1 s: 1515.3
