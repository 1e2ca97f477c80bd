# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedGoal-v1
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: goal time 0.3 s
    none: 198.6017721974291
    none_ci95: 20.65904717624024
    oracle: 1418.3273684499356
    oracle_ci95: 112.11390950831637
    selection:
      goal time 0.2 s: 1501.3
      goal time 0.3 s: 1560.6
      goal time 0.5 s: 1464.2
      goal time 1 s: 1415.5
  mif/expert+novice+fatigued/noisy/free 888a332c:
    oracle_variant: goal time 0.3 s
    none: -109.05622362797372
    none_ci95: 81.36956404091463
    oracle: 1365.5455434851883
    oracle_ci95: 37.881732436333785
    selection:
      goal time 0.2 s: 1268.3
      goal time 0.3 s: 1298.5
      goal time 0.5 s: 1266.0
      goal time 1 s: 1200.2
  mif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 232.8336985306372
    none_ci95: 22.095643042296018
    oracle: 1577.6895805942402
    oracle_ci95: 75.0938333428528
    selection:
      goal time 0.2 s: 1394.5
      goal time 0.3 s: 1497.5
      goal time 0.5 s: 1296.1
      goal time 1 s: 1267.0
  mif/expert/none/free:
    oracle_variant: goal time 0.3 s
    none: 268.823496563658
    none_ci95: 14.474506954647048
    oracle: 1618.8905174582105
    oracle_ci95: 41.86598009024033
    selection:
      goal time 0.2 s: 1624.6
      goal time 0.3 s: 1650.0
      goal time 0.5 s: 1563.7
      goal time 1 s: 1390.4
  mif/fatigued/none/free:
    oracle_variant: goal time 0.2 s
    none: 250.31098690186795
    none_ci95: 8.880871944514633
    oracle: 1592.3838830388268
    oracle_ci95: 33.75244418379817
    selection:
      goal time 0.2 s: 1623.1
      goal time 0.3 s: 1562.9
      goal time 0.5 s: 1532.3
      goal time 1 s: 1493.2
  mif/novice/none/free:
    oracle_variant: goal time 0.3 s
    none: 13.33198828898248
    none_ci95: 193.7903066133998
    oracle: 1427.7086928852543
    oracle_ci95: 92.28977763989077
    selection:
      goal time 0.2 s: 1418.5
      goal time 0.3 s: 1504.0
      goal time 0.5 s: 1375.2
      goal time 1 s: 1257.7
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.2 s
    none: -243.4000103160164
    none_ci95: 129.32063286964356
    oracle: 1402.950202119648
    oracle_ci95: 87.66686382789486
    selection:
      goal time 0.2 s: 1365.2
      goal time 0.3 s: 1218.7
      goal time 0.5 s: 1326.8
      goal time 1 s: 1136.9
  umif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 220.49318689095352
    none_ci95: 34.27768441175907
    oracle: 1524.4837466523447
    oracle_ci95: 42.14880839166585
    selection:
      goal time 0.2 s: 1350.8
      goal time 0.3 s: 1390.3
      goal time 0.5 s: 1310.9
      goal time 1 s: 1209.6
