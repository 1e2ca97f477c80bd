# [TMDB] appendix I: the MIF controller (34) with the velocity-field assist on
# (Figs. 2-8). Paper gains ks = 100, beta1 + beta2 = 100, alpha1 = alpha2 = 2;
# target M_T = I, B_T = K_T = 0; F_H = (-sin t, -cos t), F_E = -0.18 xs' - 0.3 xs (185).
description: "[TMDB] appendix I: MIF, velocity-field assist on (Figs. 2-8)"
kind: teleoperator
simulation:
  controller: mif
  episode_length: 20.0
  dt_control: 0.001
  target_system: {mass: 1.0, damping: 0.0, stiffness: 0.0, max_substep: 0.0001, start: given,
           xi0: [0.0, 1.0], eta0: [1.0, 0.0]}
  velocity_field: {gamma: 1.0}
  gains: {mif: {ks: 100.0, beta: 100.0, alpha1: 2.0, alpha2: 2.0}}
  operator: {type: paper}
  world: {type: paper_spring, stiffness: 0.3, damping: 0.18}
runs:
  assist_off: {velocity_field: {gamma: 0.0}}
figures:
  - {file: fig02_desired_path.png, figure: path, runs: [assist_off, main],
     labels: {assist_off: "assist disabled (gamma = 0)", main: "assist enabled (gamma = 1)"},
     title: "[TMDB] Fig. 2: desired end-effector position xi_d (MIF)"}
  - {file: fig03_master_position.png, figure: signal, signal: xm,
     title: "[TMDB] Fig. 3: master end-effector position xm(t), gamma = 1"}
  - {file: fig04_slave_position.png, figure: signal, signal: xs,
     title: "[TMDB] Fig. 4: slave end-effector position xs(t), gamma = 1"}
  - {file: fig05_tracking_error.png, figure: signal, signal: e11,
     title: "[TMDB] Fig. 5: master tracking error e11(t), gamma = 1"}
  - {file: fig06_coordination_error.png, figure: signal, signal: e12,
     title: "[TMDB] Fig. 6: coordination error e12(t), gamma = 1"}
  - {file: fig07_master_input.png, figure: signal, signal: T1,
     title: "[TMDB] Fig. 7: control input of the master T1(t), gamma = 1"}
  - {file: fig08_slave_input.png, figure: signal, signal: T2,
     title: "[TMDB] Fig. 8: control input of the slave T2(t), gamma = 1"}
