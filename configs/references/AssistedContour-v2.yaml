# the reference returns of the normalised score (docs/scoring.md); written by
# `teleop-gym references`: do not edit
version: 1
env_id: TeleopGym/AssistedContour-v2
seeds: 0..49
none: no_assist
oracle: oracle_assist, the cell's best variant on seeds 10000..10009
cells:
  mif/distracted/none/free:
    oracle_variant: pull 1, drive by field
    none: 11896.067619047612
    none_ci95: 138.6945931571147
    oracle: 12092.037120101408
    oracle_ci95: 140.62144184955204
    selection:
      pull 1, drive by field: 12243.1
      pull 1, drive by force: 12240.0
      pull 0.5, drive by field: 12237.4
      pull 0.5, drive by force: 12236.2
      pull 0, drive by field: 12030.1
      pull 0, drive by force: 12104.6
  mif/expert+novice+fatigued/laggy/free:
    oracle_variant: pull 0.5, drive by force
    none: 9864.28902563638
    none_ci95: 279.81377266572395
    oracle: 9831.865010986077
    oracle_ci95: 285.08960593281466
    selection:
      pull 1, drive by field: 9796.2
      pull 1, drive by force: 9803.8
      pull 0.5, drive by field: 9798.4
      pull 0.5, drive by force: 9805.5
      pull 0, drive by field: 9503.1
      pull 0, drive by force: 9663.0
  mif/expert+novice+fatigued/noisy/free:
    oracle_variant: pull 1, drive by field
    none: 7682.857264042875
    none_ci95: 105.55477505004755
    oracle: 9668.310532022124
    oracle_ci95: 78.34050878939411
    selection:
      pull 1, drive by field: 9579.0
      pull 1, drive by force: 9551.4
      pull 0.5, drive by field: 9578.7
      pull 0.5, drive by force: 9551.4
      pull 0, drive by field: 8629.2
      pull 0, drive by force: 9033.5
  mif/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by force
    none: 12785.503348166478
    none_ci95: 59.72306868360045
    oracle: 13090.310899705202
    oracle_ci95: 35.25402654385743
    selection:
      pull 1, drive by field: 13041.3
      pull 1, drive by force: 13045.0
      pull 0.5, drive by field: 13039.4
      pull 0.5, drive by force: 13040.9
      pull 0, drive by field: 12769.4
      pull 0, drive by force: 12810.8
  mif/expert/none/free:
    oracle_variant: pull 1, drive by field
    none: 12688.846531495858
    none_ci95: 6.062924905317781
    oracle: 13083.602662757887
    oracle_ci95: 3.2885125501556005
    selection:
      pull 1, drive by field: 13090.6
      pull 1, drive by force: 13090.6
      pull 0.5, drive by field: 13087.4
      pull 0.5, drive by force: 13089.7
      pull 0, drive by field: 12602.7
      pull 0, drive by force: 12712.4
  mif/fatigued/none/free:
    oracle_variant: pull 1, drive by force
    none: 13001.344617565384
    none_ci95: 4.628882200882588
    oracle: 13179.381124111153
    oracle_ci95: 2.4981731016261364
    selection:
      pull 1, drive by field: 13181.1
      pull 1, drive by force: 13181.3
      pull 0.5, drive by field: 13180.2
      pull 0.5, drive by force: 13180.5
      pull 0, drive by field: 13042.4
      pull 0, drive by force: 13063.7
  mif/novice/none/free:
    oracle_variant: pull 1, drive by force
    none: 12628.265903630303
    none_ci95: 56.44288759788227
    oracle: 12987.93431842594
    oracle_ci95: 45.695785506922476
    selection:
      pull 1, drive by field: 12990.1
      pull 1, drive by force: 12998.0
      pull 0.5, drive by field: 12985.3
      pull 0.5, drive by force: 12993.3
      pull 0, drive by field: 12777.4
      pull 0, drive by force: 12807.8
  spsd/expert+novice+fatigued/none/free:
    oracle_variant: pull 1, drive by force
    none: 12590.022081868821
    none_ci95: 65.24437300418818
    oracle: 12954.43007725927
    oracle_ci95: 43.25630818308107
    selection:
      pull 1, drive by field: 12885.8
      pull 1, drive by force: 12889.7
      pull 0.5, drive by field: 12879.8
      pull 0.5, drive by force: 12883.1
      pull 0, drive by field: 12803.0
      pull 0, drive by force: 12845.2
  umif/expert+novice+fatigued/none/free:
    oracle_variant: pull 0, drive by force
    none: 12989.84411204471
    none_ci95: 49.45168909994979
    oracle: 12999.196119421013
    oracle_ci95: 47.208935112102466
    selection:
      pull 1, drive by field: 12645.1
      pull 1, drive by force: 12658.0
      pull 0.5, drive by field: 12819.0
      pull 0.5, drive by force: 12837.5
      pull 0, drive by field: 12903.6
      pull 0, drive by force: 12934.9
