# [ZAS] section V: SP-SD+ against S-K'01 on the 2-DOF direct-drive arm, tracking
# q_d(t) = (pi/4 + sin t, cos t) from rest at q = 0, sampled at 2.5 ms.
description: "[ZAS] section V: SP-SD+ vs S-K'01 (Figs. 2-3)"
kind: tracking
tracking:
  arm: zas_arm
  episode_length: 20.0
  dt: 0.0025
  substeps: 5
  trajectory: {offset: [0.7853981633974483, 0.0], amplitude: [1.0, 1.0], omega: [1.0, 1.0],
               phase: [0.0, 1.5707963267948966]}
  max_joint_velocity: 1.0       # B_dv
  max_joint_acceleration: 1.0   # B_da
  controllers:
    spsd: {family: spsd, K1: [150.0, 10.0], K2: [500.0, 150.0], A: [150.0, 150.0],
           B: [10.0, 15.0], bounds1: [65.0, 5.0], bounds2: [25.0, 2.5], linear_ratio: 0.9}
    sk01: {family: sk01, A: [150.0, 150.0], B: [10.0, 15.0],
           bounds1: [14.0, 0.5], bounds2: [90.0, 7.5]}
  figures: {errors: fig02_position_errors.png, torques: fig03_control_torques.png,
            title: "SP-SD+ vs S-K'01"}
