# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedGoal-v3
seeds: '0 .. episodes - 1 of each cell: blocks of 50 until both intervals are under
  2 normalised points (at most 1000)'
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/heldout population/laggy/free:
    oracle_variant: goal time 0.5 s
    none: 138.90606094090003
    none_ci95: 7.683040528068091
    oracle: 1080.3072286350184
    oracle_ci95: 18.641939029716873
    episodes: 900
    ci95_points:
      none: 0.82
      oracle: 1.98
    none_failures: 0
    selection:
      goal time 0.2 s: 983.7
      goal time 0.3 s: 927.6
      goal time 0.5 s: 1004.0
      goal time 1 s: 896.2
  mif/heldout population/noisy/free 888a332c:
    oracle_variant: goal time 0.2 s
    none: -111.93949655017911
    none_ci95: 14.834740694790117
    oracle: 1110.7757660609823
    oracle_ci95: 23.09231947647808
    episodes: 250
    ci95_points:
      none: 1.21
      oracle: 1.89
    none_failures: 0
    selection:
      goal time 0.2 s: 1170.8
      goal time 0.3 s: 1160.4
      goal time 0.5 s: 1123.5
      goal time 1 s: 1021.4
  mif/heldout population/none/free:
    oracle_variant: goal time 0.2 s
    none: 176.38518355924245
    none_ci95: 14.535775472223571
    oracle: 1323.088249040971
    oracle_ci95: 22.02503735826121
    episodes: 350
    ci95_points:
      none: 1.27
      oracle: 1.92
    none_failures: 0
    selection:
      goal time 0.2 s: 1371.5
      goal time 0.3 s: 1301.9
      goal time 0.5 s: 1258.3
      goal time 1 s: 1270.8
  mif/train population/laggy/free:
    oracle_variant: goal time 0.3 s
    none: 134.78911746047035
    none_ci95: 10.49986207227013
    oracle: 1268.3463192576792
    oracle_ci95: 22.390649420729357
    episodes: 650
    ci95_points:
      none: 0.93
      oracle: 1.98
    none_failures: 0
    selection:
      goal time 0.2 s: 1147.4
      goal time 0.3 s: 1249.2
      goal time 0.5 s: 1196.8
      goal time 1 s: 1090.0
  mif/train population/noisy/free 888a332c:
    oracle_variant: goal time 0.3 s
    none: -127.92502468781645
    none_ci95: 21.85309770728073
    oracle: 1275.7831920065153
    oracle_ci95: 24.954386142742095
    episodes: 150
    ci95_points:
      none: 1.56
      oracle: 1.78
    none_failures: 0
    selection:
      goal time 0.2 s: 1225.4
      goal time 0.3 s: 1283.8
      goal time 0.5 s: 1248.1
      goal time 1 s: 1156.5
  mif/train population/none/free:
    oracle_variant: goal time 0.5 s
    none: 158.81600074438077
    none_ci95: 23.993887709422463
    oracle: 1430.7780312071827
    oracle_ci95: 22.41655310625744
    episodes: 200
    ci95_points:
      none: 1.89
      oracle: 1.76
    none_failures: 0
    selection:
      goal time 0.2 s: 1439.7
      goal time 0.3 s: 1455.3
      goal time 0.5 s: 1488.5
      goal time 1 s: 1307.1
  spsd/heldout population/none/free:
    oracle_variant: goal time 0.3 s
    none: -168.2542576122304
    none_ci95: 17.566133193796134
    oracle: 1208.650534563281
    oracle_ci95: 25.536008182071267
    episodes: 300
    ci95_points:
      none: 1.28
      oracle: 1.85
    none_failures: 0
    selection:
      goal time 0.2 s: 1244.3
      goal time 0.3 s: 1289.0
      goal time 0.5 s: 1112.2
      goal time 1 s: 1023.5
  spsd/train population/none/free:
    oracle_variant: goal time 0.3 s
    none: -165.31463323053157
    none_ci95: 27.670576985437812
    oracle: 1365.0853797883174
    oracle_ci95: 24.87267914064836
    episodes: 150
    ci95_points:
      none: 1.81
      oracle: 1.63
    none_failures: 0
    selection:
      goal time 0.2 s: 1327.7
      goal time 0.3 s: 1422.3
      goal time 0.5 s: 1260.4
      goal time 1 s: 1213.6
  umif/heldout population/none/free:
    oracle_variant: goal time 0.2 s
    none: 151.6800498688589
    none_ci95: 16.20774440503502
    oracle: 1324.3698406164813
    oracle_ci95: 22.625821407730296
    episodes: 300
    ci95_points:
      none: 1.38
      oracle: 1.93
    none_failures: 0
    selection:
      goal time 0.2 s: 1354.1
      goal time 0.3 s: 1319.3
      goal time 0.5 s: 1293.0
      goal time 1 s: 1205.5
  umif/train population/none/free:
    oracle_variant: goal time 0.2 s
    none: 138.15414626365873
    none_ci95: 24.36757642636003
    oracle: 1452.1924356170928
    oracle_ci95: 20.75922241005816
    episodes: 200
    ci95_points:
      none: 1.85
      oracle: 1.58
    none_failures: 0
    selection:
      goal time 0.2 s: 1521.5
      goal time 0.3 s: 1476.2
      goal time 0.5 s: 1403.7
      goal time 1 s: 1317.0
