# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 2
env_id: TeleopGym/AssistedGoal-v1
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: goal time 0.3 s
    none: 198.6017721974291
    none_ci95: 20.65904717624024
    oracle: 1527.9571006070553
    oracle_ci95: 36.464962130089305
    episodes: 50
    ci95_points:
      none: 1.55
      oracle: 2.74
    none_failures: 0
    selection:
      goal time 0.2 s: 1501.3
      goal time 0.3 s: 1575.6
      goal time 0.5 s: 1464.2
      goal time 1 s: 1432.4
  mif/expert+novice+fatigued/noisy/free 888a332c:
    oracle_variant: goal time 0.3 s
    none: -109.05622362797372
    none_ci95: 81.36956404091463
    oracle: 1375.7313989064785
    oracle_ci95: 37.83654889416335
    episodes: 50
    ci95_points:
      none: 5.48
      oracle: 2.55
    none_failures: 1
    selection:
      goal time 0.2 s: 1299.2
      goal time 0.3 s: 1334.0
      goal time 0.5 s: 1306.1
      goal time 1 s: 1245.2
  mif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.3 s
    none: 232.8336985306372
    none_ci95: 22.095643042296018
    oracle: 1620.100318073682
    oracle_ci95: 40.21613333871189
    episodes: 50
    ci95_points:
      none: 1.59
      oracle: 2.9
    none_failures: 0
    selection:
      goal time 0.2 s: 1583.0
      goal time 0.3 s: 1638.0
      goal time 0.5 s: 1527.7
      goal time 1 s: 1350.1
  mif/expert/none/free:
    oracle_variant: goal time 0.3 s
    none: 268.823496563658
    none_ci95: 14.474506954647048
    oracle: 1618.8905174582105
    oracle_ci95: 41.86598009024033
    episodes: 50
    ci95_points:
      none: 1.07
      oracle: 3.1
    none_failures: 0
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
    episodes: 50
    ci95_points:
      none: 0.66
      oracle: 2.51
    none_failures: 0
    selection:
      goal time 0.2 s: 1623.1
      goal time 0.3 s: 1562.9
      goal time 0.5 s: 1532.3
      goal time 1 s: 1493.2
  mif/novice/none/free:
    oracle_variant: goal time 0.3 s
    none: 13.33198828898248
    none_ci95: 193.7903066133998
    oracle: 1544.010388956034
    oracle_ci95: 40.943114028164295
    episodes: 50
    ci95_points:
      none: 12.66
      oracle: 2.67
    none_failures: 4
    selection:
      goal time 0.2 s: 1454.8
      goal time 0.3 s: 1628.9
      goal time 0.5 s: 1515.8
      goal time 1 s: 1381.4
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.2 s
    none: -243.4000103160164
    none_ci95: 129.32063286964356
    oracle: 1460.705498691241
    oracle_ci95: 59.22663045508288
    episodes: 50
    ci95_points:
      none: 7.59
      oracle: 3.48
    none_failures: 1
    selection:
      goal time 0.2 s: 1476.5
      goal time 0.3 s: 1394.5
      goal time 0.5 s: 1462.1
      goal time 1 s: 1263.8
  umif/expert+novice+fatigued/none/free:
    oracle_variant: goal time 0.5 s
    none: 220.49318689095352
    none_ci95: 34.27768441175907
    oracle: 1493.4224582801946
    oracle_ci95: 46.794704706749776
    episodes: 50
    ci95_points:
      none: 2.69
      oracle: 3.68
    none_failures: 0
    selection:
      goal time 0.2 s: 1529.6
      goal time 0.3 s: 1545.5
      goal time 0.5 s: 1595.1
      goal time 1 s: 1347.7
