# UMIF with force reflection (docs/model.md 5a, an extension of [TMDB]): the master's target
# is driven by the observer's estimate of F_H + F_E, the plant receives the physical
# forces. Aligned start: both arms on xi1(0) = (0, 1) moving with xi1'(0). Assist on.
description: "UMIF with force reflection (docs/model.md 5a), aligned start, assist on"
kind: teleoperator
simulation:
  controller: umif
  episode_length: 20.0
  dt_control: 0.001
  initial: {placement: target}
  target_system: {mass: 1.0, damping: 0.0, stiffness: 0.0, max_substep: 0.0001, start: given,
           xi0: [0.0, 1.0], eta0: [1.0, 0.0]}
  velocity_field: {gamma: 1.0}
  gains: {umif: {ks: 100.0, beta: 100.0, alpha: 1.0, target_input: estimated_forces,
                 paper_force_scaling: false}}
  operator: {type: paper}
  world: {type: paper_spring, stiffness: 0.3, damping: 0.18}
runs:
  free_space: {world: {type: free}}
figures:
  - {file: desired_path.png, figure: path, runs: [main, free_space],
     labels: {main: "F_E of (185)", free_space: "F_E = 0"},
     title: "UMIF with force reflection: desired path xi_d1 (cf. [TMDB] Fig. 9)"}
  - {file: master_position.png, figure: signal, signal: xm,
     title: "UMIF with force reflection: master position xm(t) (cf. [TMDB] Fig. 10)"}
  - {file: slave_position.png, figure: signal, signal: xs,
     title: "UMIF with force reflection: slave position xs(t) (cf. [TMDB] Fig. 11)"}
  - {file: tracking_error.png, figure: signal, signal: e11,
     title: "UMIF with force reflection: tracking error e11(t) (cf. [TMDB] Fig. 12)"}
  - {file: coordination_error.png, figure: signal, signal: e12,
     title: "UMIF with force reflection: coordination error e12(t) (cf. [TMDB] Fig. 13)"}
  - {file: master_input.png, figure: signal, signal: T1,
     title: "UMIF with force reflection: master input T1(t) (cf. [TMDB] Fig. 14)"}
  - {file: slave_input.png, figure: signal, signal: T2,
     title: "UMIF with force reflection: slave input T2(t) (cf. [TMDB] Fig. 15)"}
  - {file: observer_output.png, figure: signal, signal: Fhat,
     title: "UMIF with force reflection: observer output Fhat(t) (cf. [TMDB] Fig. 16)"}
