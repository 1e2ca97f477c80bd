# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedIntent-v1
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/distracted/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 11379.063124255767
    none_ci95: 134.89500460085037
    oracle: 12162.219255214452
    oracle_ci95: 134.209410289302
    selection:
      pull 1, drive by field: 12288.1
      pull 1, drive by force: 12172.5
      pull 0.5, drive by field: 12288.5
      pull 0.5, drive by force: 12172.5
      pull 0, drive by field: 12174.7
      pull 0, drive by force: 12013.1
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: pull 0.5, drive by field
    none: 10911.280289624981
    none_ci95: 205.55542367142272
    oracle: 11841.419571380697
    oracle_ci95: 239.0951280000591
    selection:
      pull 1, drive by field: 11699.7
      pull 1, drive by force: 11550.8
      pull 0.5, drive by field: 11703.1
      pull 0.5, drive by force: 11549.3
      pull 0, drive by field: 11566.7
      pull 0, drive by force: 11386.0
  mif/expert+novice+fatigued/noisy/free:
    oracle_variant: pull 0.5, drive by field
    none: 6351.872098609046
    none_ci95: 132.36583831017413
    oracle: 11835.261637685786
    oracle_ci95: 96.10510048932142
    selection:
      pull 1, drive by field: 11814.5
      pull 1, drive by force: 10878.3
      pull 0.5, drive by field: 11815.8
      pull 0.5, drive by force: 10877.6
      pull 0, drive by field: 11255.9
      pull 0, drive by force: 10223.3
  mif/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 11383.859229954207
    none_ci95: 242.1444888504834
    oracle: 13117.331484938553
    oracle_ci95: 40.9838185025343
    selection:
      pull 1, drive by field: 13061.0
      pull 1, drive by force: 12828.6
      pull 0.5, drive by field: 13060.3
      pull 0.5, drive by force: 12828.4
      pull 0, drive by field: 12891.0
      pull 0, drive by force: 12606.8
  mif/expert/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 12346.81398840664
    none_ci95: 108.3071148426005
    oracle: 13173.840544534889
    oracle_ci95: 2.539456952548644
    selection:
      pull 1, drive by field: 13175.3
      pull 1, drive by force: 13029.7
      pull 0.5, drive by field: 13175.9
      pull 0.5, drive by force: 13028.6
      pull 0, drive by field: 13093.9
      pull 0, drive by force: 12907.2
  mif/fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 11139.50294021674
    none_ci95: 258.8631950022584
    oracle: 13192.069032724765
    oracle_ci95: 2.175691088117893
    selection:
      pull 1, drive by field: 13191.8
      pull 1, drive by force: 12993.5
      pull 0.5, drive by field: 13191.3
      pull 0.5, drive by force: 12992.3
      pull 0, drive by field: 13073.5
      pull 0, drive by force: 12744.0
  mif/novice/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 11509.340288140731
    none_ci95: 198.773130998987
    oracle: 12977.486316947143
    oracle_ci95: 50.36872279288705
    selection:
      pull 1, drive by field: 12980.4
      pull 1, drive by force: 12672.0
      pull 0.5, drive by field: 12980.8
      pull 0.5, drive by force: 12671.9
      pull 0, drive by field: 12755.3
      pull 0, drive by force: 12414.6
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by field
    none: 11073.368870013075
    none_ci95: 243.16284943598083
    oracle: 12892.521923554352
    oracle_ci95: 47.53925626467735
    selection:
      pull 1, drive by field: 12820.4
      pull 1, drive by force: 12552.7
      pull 0.5, drive by field: 12817.7
      pull 0.5, drive by force: 12547.4
      pull 0, drive by field: 12688.6
      pull 0, drive by force: 12293.5
  umif/expert+novice+fatigued/none/free:
    oracle_variant: pull 0.5, drive by field
    none: 11383.99279908165
    none_ci95: 243.08171962234806
    oracle: 13082.394387421686
    oracle_ci95: 43.43733556629235
    selection:
      pull 1, drive by field: 13027.2
      pull 1, drive by force: 12807.3
      pull 0.5, drive by field: 13027.4
      pull 0.5, drive by force: 12804.8
      pull 0, drive by field: 12883.3
      pull 0, drive by force: 12608.5
