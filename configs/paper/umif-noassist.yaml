# [TMDB] appendix J with the assist off. docs/model.md 7 expects this run to reach the
# workspace boundary after about 3 s: the model cannot finish it, and the
# reproduction reports that end (reason and time in metrics.json), untuned.
description: "[TMDB] appendix J: UMIF, paper target and force scaling, assist off (Fig. 9)"
kind: teleoperator
simulation:
  controller: umif
  episode_length: 20.0
  dt_control: 0.001
  target_system: {mass: 1.0, damping: 0.0, stiffness: 0.0, max_substep: 0.0001, start: given,
           xi0: [0.0, 1.0], eta0: [1.0, 0.0]}
  velocity_field: {gamma: 0.0}
  gains: {umif: {ks: 100.0, beta: 100.0, alpha: 1.0, target_input: coupled,
                 paper_force_scaling: true}}
  operator: {type: paper}
  world: {type: paper_spring, stiffness: 0.3, damping: 0.18}
runs:
  assist_on: {velocity_field: {gamma: 1.0}}
  unscaled_assist_on: {velocity_field: {gamma: 1.0}, gains: {umif: {paper_force_scaling: false}}}
figures:
  - {file: fig09_desired_path.png, figure: path, runs: [main, assist_on, unscaled_assist_on],
     labels: {main: "assist disabled (gamma = 0)", assist_on: "assist enabled (gamma = 1)",
              unscaled_assist_on: "assist enabled, unscaled forces"},
     title: "[TMDB] Fig. 9: desired end-effector position xi_d1 (UMIF)"}
  - {file: tracking_error_noassist.png, figure: signal, signal: e11,
     title: "UMIF tracking error e11(t), gamma = 0 (cf. [TMDB] Fig. 12)"}
  - {file: observer_output_noassist.png, figure: signal, signal: Fhat,
     title: "UMIF observer output Fhat(t), gamma = 0 (cf. [TMDB] Fig. 16)"}
