# Teleoperation over a delayed channel (docs/model.md 10, docs/delay.md): every
# controller with no passivity tool, wave variables (Niemeyer and Slotine 1991) and
# the time-domain passivity approach (Hannaford and Ryu 2002; Ryu, Artigas and
# Preusche 2010) at one-way delays of 0 to 500 ms, pressing the wall scene and
# tracing the groove; then the Z-width of the wall's virtual coupling against delay.
description: "the sites over a delayed channel: stability, energy and transparency"
kind: delay
simulation:
  dt_control: 0.001
  dt_agent: 0.02
  episode_length: 10.0
  initial: {placement: contour}
  target_system: {start: aligned}  # at rest with the master (the environments' start)
  gains: {umif: {target_input: estimated_forces}}  # UMIF with force reflection (5a)
  velocity_field: {gamma: 0.0}
  contour: {start_phase: 1.5707963267948966}
  channel: {wave_impedance: 10.0, wave_filter: 20.0}
sweep:
  delays: [0.0, 0.01, 0.05, 0.1, 0.25, 0.5]
  controllers: [mif, umif, umif_per_arm, spsd]
  variants:  # UMIF with one observer per arm, each on its own site (docs/model.md 5b)
    umif_per_arm: {controller: umif, gains: {umif: {observer: per_arm}}}
  passivity: [none, wave, tdpa, tdpa_coupled]
  position_coupling: 500.0  # [N/m] tdpa_coupled's spring (the wall coupling's stiffness)
  press:
    world: {type: wall}
    operator: {type: constant, constant: {force: [0.0, 5.0]}}
  groove:
    world: {type: groove}
    operator: {type: human}
  press_seconds: 8.0  # the spread over the last 4 s: a 500 ms delay settles in seconds
  groove_seconds: 10.0
  push: 5.0
  surface: 1.0
  stable_spread: 0.2
  rates:  # a packet every 2, 4 and 10 ticks, with the tool that holds at every delay
    controllers: [mif, umif_per_arm]
    passivity: [tdpa_coupled]
    rates: [500.0, 250.0, 100.0]
    delays: [0.0, 0.1, 0.5]
  zwidth:
    controller: mif
    passivity: none
    delays: [0.0, 0.01, 0.05]
    stiffness: [100.0, 300.0, 1000.0, 3000.0]
    damping: [2.0, 10.0, 30.0]
