# [TMDB] appendix I with the assist off (gamma = 0): Fig. 1 (free space, the user
# alone draws a circle), Fig. 2's assist-off path, and this run's signals.
description: "[TMDB] appendix I: MIF, velocity-field assist off (Figs. 1-2)"
kind: teleoperator
simulation:
  controller: mif
  episode_length: 20.0
  dt_control: 0.001
  target_system: {mass: 1.0, damping: 0.0, stiffness: 0.0, max_substep: 0.0001, start: given,
           xi0: [0.0, 1.0], eta0: [1.0, 0.0]}
  velocity_field: {gamma: 0.0}
  gains: {mif: {ks: 100.0, beta: 100.0, alpha1: 2.0, alpha2: 2.0}}
  operator: {type: paper}
  world: {type: paper_spring, stiffness: 0.3, damping: 0.18}
runs:
  free_space: {world: {type: free}}
  assist_on: {velocity_field: {gamma: 1.0}}
figures:
  - {file: fig01_desired_path_free_space.png, figure: path, runs: [free_space],
     labels: {free_space: "gamma = 0, F_E = 0"},
     title: "[TMDB] Fig. 1: desired end-effector position xi_d, gamma = 0, F_E = 0"}
  - {file: fig02_desired_path.png, figure: path, runs: [main, assist_on],
     labels: {main: "assist disabled (gamma = 0)", assist_on: "assist enabled (gamma = 1)"},
     title: "[TMDB] Fig. 2: desired end-effector position xi_d (MIF)"}
  - {file: tracking_error_noassist.png, figure: signal, signal: e11,
     title: "MIF tracking error e11(t), gamma = 0 (cf. [TMDB] Fig. 5)"}
  - {file: coordination_error_noassist.png, figure: signal, signal: e12,
     title: "MIF coordination error e12(t), gamma = 0 (cf. [TMDB] Fig. 6)"}
  - {file: master_input_noassist.png, figure: signal, signal: T1,
     title: "MIF master input T1(t), gamma = 0 (cf. [TMDB] Fig. 7)"}
