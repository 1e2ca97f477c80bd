# The goals human's populations, version 2 (docs/operators.md, "Population"):
# AssistedGoal-v3 draws each episode's human from one of them, as AssistedGoal-v2 from
# version 1 (goals.yaml), a type by its weight, then every option of `ranges` uniformly
# in [low, high] (the type's own ranges replace the population's). Version 2 is version
# 1 aligned with people (docs/human.md; docs/reports/2026-12-24-population-vs-people.md):
# - two fixes of docs/human.md in every human: a reaction time of its own delay, at
#   least 0.15 s (`reaction_floor`), and an elongated arm (`stiffness_ratio` and
#   `stiffness_angle`, drawn);
# - the held-out delay at most 0.27 s (above it the measured reaction time leaves
#   people's range; a longer hesitation is the late type's `signal_delay`);
# - tremor from 0.15 N (under about 0.13 N the tremor while moving is under people's).
# Every other range and every type is version 1's. The reaches by iterative corrections
# (`goal_approach` with `max_lead` 1 m) are not in it: they model a human that moves the
# device to a target alone, and with them a signaller's intended point runs on to its
# goal, so it never lets go (docs/operators.md, "Population", version 2). A change of this file is a new
# version of it and of every id that draws from it.
version: 2
sources:
  delay: "McRuer and Jex 1967: effective delay 0.1-0.25 s; simple visual reaction times 0.19-0.3 s (Welford 1980)"
  lag: "McRuer crossover model: neuromuscular lag 0.1-0.2 s"
  stiffness: "Mussa-Ivaldi, Hogan, Bizzi 1985; Burdet et al. 2001: planar hand stiffness 100-800 N/m, relaxed to co-contracted"
  damping: "Tsuji et al. 1995: arm endpoint damping 5-40 N s/m"
  max_force: "a choice within comfortable sustained hand forces on a haptic handle (5-15 N)"
  tremor: "Elble and Koller 1990: physiological tremor 8-12 Hz, force amplitudes of 0.05-0.5 N"
  tremor_band: "Lakie et al. 2015: physiological tremor peaks at 6-12 Hz"
  motor_noise: "Harris and Wolpert 1998; Jones, Hamilton, Wolpert 2002: force coefficient of variation 2-12 %"
  pace_factor: "a choice: the human alone on the heavy device keeps 35-90 % of the task pace"
  goal_dwell: "a choice: holds of 0.5-3 s at a station"
  goal_release: "a choice: signals of 0.2-1 s before letting go (v1's human: 0.5 s)"
  release_tolerance: "a choice: 6-25 cm off its intended point before it takes over (v1's human: 15 cm)"
  goal_change: "a choice: a change of mind every 8 s or more on average (v1's human: 0.05 /s)"
  change_rate: "a choice: a reversal, pause or detour every 10 s or more on average"
  signal_pulse: "a choice: pulses of 80-200 ms, the length of a deliberate tap"
  signal_delay: "a choice: 0.3-1 s of hesitation, beyond a reaction time"
  takeover_gain: "a choice: co-contraction raises hand stiffness 1.5-3 fold (Burdet et al. 2001)"
  reaction_floor: "Welford 1980; Kosinski 2013: simple visual reaction times 0.18-0.25 s; measured on the model, the reaction is its goal_reaction plus 0.03 s (docs/human.md)"
  stiffness_ratio: "Mussa-Ivaldi, Hogan and Bizzi 1985: the planar stiffness ellipse's axes about 2-4 to 1 (training); 1.5-6 to 1 over subjects and postures (held-out)"
  stiffness_angle: "Mussa-Ivaldi, Hogan and Bizzi 1985: the major axis points roughly at the shoulder (90 deg here), turning by tens of degrees over the workspace"
populations:
  train:
    description: "three types within the narrower ranges: the benchmark's training humans"
    human: {goal_dwell: [1.0, 2.0]}
    reaction_floor: 0.15
    ranges:
      delay: [0.12, 0.25]
      lag: [0.08, 0.15]
      stiffness: [150.0, 450.0]
      damping: [12.0, 30.0]
      max_force: [7.0, 12.0]
      tremor: [0.15, 0.3]
      motor_noise: [0.03, 0.08]
      pace_factor: [0.45, 0.75]
      goal_release: [0.35, 0.7]
      release_tolerance: [0.1, 0.2]
      goal_change: [0.02, 0.08]
      change_rate: [0.0, 0.05]
      stiffness_ratio: [2.0, 4.0]
      stiffness_angle: [80.0, 100.0]
    types:
      signaller:
        description: "pushes toward its goal, then lets go (AssistedGoal-v1's human)"
        weight: 1
        human: {release_gain: 0.0}
      steerer:
        description: "steers all the way and brakes at its goal (AssistedGoal-v0's human)"
        weight: 1
        human: {goal_release: 0.0}
      pulser:
        description: "signals with short pulses and rests between them, then lets go"
        weight: 1
        human: {release_gain: 0.0}
        ranges:
          signal_pulse: [0.08, 0.15]
          goal_release: [0.5, 0.9]
  heldout:
    description: "six types, three of which no training human is, within wider ranges"
    human: {goal_dwell: [0.5, 3.0]}
    reaction_floor: 0.15
    ranges:
      delay: [0.1, 0.27]
      lag: [0.06, 0.2]
      stiffness: [100.0, 600.0]
      damping: [5.0, 40.0]
      max_force: [5.0, 15.0]
      tremor: [0.15, 0.5]
      motor_noise: [0.02, 0.12]
      pace_factor: [0.35, 0.9]
      goal_release: [0.2, 1.0]
      release_tolerance: [0.06, 0.25]
      goal_change: [0.0, 0.12]
      change_rate: [0.0, 0.1]
      stiffness_ratio: [1.5, 6.0]
      stiffness_angle: [65.0, 115.0]
    types:
      signaller:
        description: "pushes toward its goal, then lets go"
        weight: 1
        human: {release_gain: 0.0}
      steerer:
        description: "steers all the way and brakes at its goal"
        weight: 1
        human: {goal_release: 0.0}
      pulser:
        description: "signals with short pulses and rests between them, then lets go"
        weight: 1
        human: {release_gain: 0.0}
        ranges:
          signal_pulse: [0.08, 0.2]
          goal_release: [0.5, 1.0]
      clinger:
        description: "never lets go: after its signal its hand stays on the handle with most of its arm's gains, following the slave and damping its motion"
        weight: 1
        ranges:
          release_gain: [0.6, 1.0]
      fighter:
        description: "takes over early and hard: a small tolerance, and its gains and force limit raised while it takes over"
        weight: 1
        human: {release_gain: 0.0}
        ranges:
          release_tolerance: [0.05, 0.1]
          takeover_gain: [1.5, 3.0]
      late:
        description: "signals late: it holds still for a while after each new goal, then signals and lets go"
        weight: 1
        human: {release_gain: 0.0}
        ranges:
          signal_delay: [0.3, 1.0]
