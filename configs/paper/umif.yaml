# [TMDB] appendix J: the UMIF controller (54), (57) with the paper target (48)-(50)
# and the paper's scaled plant forces (190) (docs/model.md 5: paper_force_scaling), assist on
# (Figs. 9-16). Gains ks = 100, beta1 + beta2 = 100, alpha = 1; M_T = I4, B_T = K_T = 0.
description: "[TMDB] appendix J: UMIF, paper target and force scaling, assist on (Figs. 9-16)"
kind: teleoperator
simulation:
  controller: umif
  episode_length: 20.0
  dt_control: 0.001
  target_system: {mass: 1.0, damping: 0.0, stiffness: 0.0, max_substep: 0.0001, start: given,
           xi0: [0.0, 1.0], eta0: [1.0, 0.0]}
  velocity_field: {gamma: 1.0}
  gains: {umif: {ks: 100.0, beta: 100.0, alpha: 1.0, target_input: coupled,
                 paper_force_scaling: true}}
  operator: {type: paper}
  world: {type: paper_spring, stiffness: 0.3, damping: 0.18}
runs:
  assist_off: {velocity_field: {gamma: 0.0}}
figures:
  - {file: fig09_desired_path.png, figure: path, runs: [assist_off, main],
     labels: {assist_off: "assist disabled (gamma = 0)", main: "assist enabled (gamma = 1)"},
     title: "[TMDB] Fig. 9: desired end-effector position xi_d1 (UMIF)"}
  - {file: fig10_master_position.png, figure: signal, signal: xm,
     title: "[TMDB] Fig. 10: master end-effector position xm(t), gamma = 1"}
  - {file: fig11_slave_position.png, figure: signal, signal: xs,
     title: "[TMDB] Fig. 11: slave end-effector position xs(t), gamma = 1"}
  - {file: fig12_tracking_error.png, figure: signal, signal: e11,
     title: "[TMDB] Fig. 12: master tracking error e11(t), gamma = 1"}
  - {file: fig13_coordination_error.png, figure: signal, signal: e12,
     title: "[TMDB] Fig. 13: coordination error e12(t), gamma = 1"}
  - {file: fig14_master_input.png, figure: signal, signal: T1,
     title: "[TMDB] Fig. 14: input of the master T1(t), gamma = 1"}
  - {file: fig15_slave_input.png, figure: signal, signal: T2,
     title: "[TMDB] Fig. 15: input of the slave T2(t), gamma = 1"}
  - {file: fig16_observer_output.png, figure: signal, signal: Fhat,
     title: "[TMDB] Fig. 16: output of the nonlinear force observer Fhat(t), gamma = 1"}
