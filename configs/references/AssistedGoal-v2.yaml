# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedGoal-v2
seeds: '0 .. episodes - 1 of each cell: blocks of 50 until both intervals are under
  2 normalised points (at most 1000)'
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/heldout population/laggy/free:
    oracle_variant: goal time 0.5 s
    none: 237.93669666413973
    none_ci95: 6.698673248464558
    oracle: 1117.5752066919692
    oracle_ci95: 17.38198887931761
    episodes: 1000
    ci95_points:
      none: 0.76
      oracle: 1.98
    none_failures: 0
    selection:
      goal time 0.2 s: 969.6
      goal time 0.3 s: 951.4
      goal time 0.5 s: 989.2
      goal time 1 s: 899.9
  mif/heldout population/noisy/free 888a332c:
    oracle_variant: goal time 0.3 s
    none: -12.664294098226055
    none_ci95: 11.904511426038688
    oracle: 1178.1762718671107
    oracle_ci95: 22.23516331191722
    episodes: 300
    ci95_points:
      none: 1.0
      oracle: 1.87
    none_failures: 0
    selection:
      goal time 0.2 s: 1156.8
      goal time 0.3 s: 1221.7
      goal time 0.5 s: 1137.1
      goal time 1 s: 1087.1
  mif/heldout population/none/free:
    oracle_variant: goal time 0.2 s
    none: 276.0511106775034
    none_ci95: 12.306136185627505
    oracle: 1388.188389085948
    oracle_ci95: 20.81239017901249
    episodes: 400
    ci95_points:
      none: 1.11
      oracle: 1.87
    none_failures: 0
    selection:
      goal time 0.2 s: 1411.8
      goal time 0.3 s: 1352.3
      goal time 0.5 s: 1353.0
      goal time 1 s: 1375.9
  mif/train population/laggy/free:
    oracle_variant: goal time 0.3 s
    none: 233.92476799578813
    none_ci95: 9.730959894961352
    oracle: 1340.2919280461658
    oracle_ci95: 22.080477196447294
    episodes: 650
    ci95_points:
      none: 0.88
      oracle: 2.0
    none_failures: 0
    selection:
      goal time 0.2 s: 1328.4
      goal time 0.3 s: 1375.1
      goal time 0.5 s: 1255.6
      goal time 1 s: 1158.6
  mif/train population/noisy/free 888a332c:
    oracle_variant: goal time 0.2 s
    none: -34.03635774003736
    none_ci95: 21.225871850242473
    oracle: 1291.604977400894
    oracle_ci95: 24.85343573111451
    episodes: 150
    ci95_points:
      none: 1.6
      oracle: 1.87
    none_failures: 0
    selection:
      goal time 0.2 s: 1334.4
      goal time 0.3 s: 1301.7
      goal time 0.5 s: 1261.6
      goal time 1 s: 1213.4
  mif/train population/none/free:
    oracle_variant: goal time 0.2 s
    none: 265.8701345234994
    none_ci95: 21.829498950750224
    oracle: 1550.4820518688998
    oracle_ci95: 21.789590475254396
    episodes: 200
    ci95_points:
      none: 1.7
      oracle: 1.7
    none_failures: 0
    selection:
      goal time 0.2 s: 1590.8
      goal time 0.3 s: 1543.3
      goal time 0.5 s: 1471.8
      goal time 1 s: 1341.5
  spsd/heldout population/none/free:
    oracle_variant: goal time 0.3 s
    none: -114.33395067908974
    none_ci95: 17.201656639819834
    oracle: 1241.34159617276
    oracle_ci95: 25.46020334036104
    episodes: 300
    ci95_points:
      none: 1.27
      oracle: 1.88
    none_failures: 0
    selection:
      goal time 0.2 s: 1162.4
      goal time 0.3 s: 1274.9
      goal time 0.5 s: 1210.8
      goal time 1 s: 1088.3
  spsd/train population/none/free:
    oracle_variant: goal time 0.3 s
    none: -101.22209107151421
    none_ci95: 28.28295268503531
    oracle: 1447.6289209315034
    oracle_ci95: 26.419834987719582
    episodes: 150
    ci95_points:
      none: 1.83
      oracle: 1.71
    none_failures: 0
    selection:
      goal time 0.2 s: 1344.6
      goal time 0.3 s: 1459.6
      goal time 0.5 s: 1281.4
      goal time 1 s: 1252.3
  umif/heldout population/none/free:
    oracle_variant: goal time 0.5 s
    none: 246.7506808161901
    none_ci95: 12.688445190885126
    oracle: 1356.3266016141042
    oracle_ci95: 21.63026600138837
    episodes: 350
    ci95_points:
      none: 1.14
      oracle: 1.95
    none_failures: 0
    selection:
      goal time 0.2 s: 1348.8
      goal time 0.3 s: 1301.7
      goal time 0.5 s: 1416.9
      goal time 1 s: 1330.1
  umif/train population/none/free:
    oracle_variant: goal time 0.2 s
    none: 258.26437379769834
    none_ci95: 21.05771279727572
    oracle: 1522.600374946096
    oracle_ci95: 22.500747830310477
    episodes: 200
    ci95_points:
      none: 1.67
      oracle: 1.78
    none_failures: 0
    selection:
      goal time 0.2 s: 1513.3
      goal time 0.3 s: 1443.6
      goal time 0.5 s: 1465.8
      goal time 1 s: 1367.9
