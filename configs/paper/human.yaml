# The scripted human measured against people (docs/human.md): each preset holds the
# master of the UMIF teleoperator with the assist off, in free space, through the
# standard human-factors experiments, and each figure is judged on a published range.
#   teleop-gym reproduce human --out out
description: "the scripted human against people: tremor, Fitts' law, reaction time, crossover, stiffness"
kind: human
experiments:
  presets: [default, expert, novice, tremor, fatigued, distracted]
  # a preset with human options over it, measured beside the presets: the fixes that
  # the next version of the human carries (docs/human.md, "The fixes")
  variants:
    # a reaction time of its own perception delay, an arm's ellipse 3 to 1 with the
    # major axis toward a shoulder across the device (+y), and trips by iterative
    # corrections whose time constant is a Fitts slope of 0.15 s/bit (0.15 / ln 2),
    # aiming at the goal itself (max_lead 1 m: its intended point does not wait at
    # 10 cm ahead of the slave)
    default+fixes:
      preset: default
      human: {goal_reaction: 0.15, stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
    novice+fixes:
      preset: novice
      human: {goal_reaction: 0.22, stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
    # the expert's perception delay (0.12 s) is a tracking delay, under people's
    # fastest simple visual reactions: it reacts at their floor, 0.15 s
    expert+fixes:
      preset: expert
      human: {goal_reaction: 0.15, stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
    tremor+fixes:
      preset: tremor
      human: {goal_reaction: 0.15, stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
    fatigued+fixes:
      preset: fatigued
      human: {goal_reaction: 0.18, stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
    distracted+fixes:
      preset: distracted
      human: {goal_reaction: 0.15, stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
  # the device: UMIF, not MIF. MIF feeds the measured hand force to its target system,
  # and with a 300 N/m arm on the handle it holds in a sustained oscillation (7 Hz,
  # 0.26 mm RMS with the controller's default B_T; 3.5 Hz, about 1 cm with B_T = 0)
  # with no tremor, noise or drift at all: a property of that loop, which would read
  # as the human's tremor (docs/human.md, "The device")
  controller: umif
  target_damping: null  # B_T [N s/m]; null: the controller's default
  seed: 0
  # holding still (the intended point fixed) and following the contour at its pace
  hold: {seconds: 25.0, settle: 5.0}
  # the goal mode's trips between stations on a hand-sized contour (radius 0.15 m:
  # 7.9-47 cm apart, nominal indices of difficulty 0.8-5.6 bits with the widths below);
  # Fitts' law for each target width (a run of ``seconds`` for each width shown to a
  # human that uses it, goal_width; one run for a human that aims at a point), each
  # trip's endpoint where it comes to rest; the reaction time from each goal's appearance
  reaches:
    contour: {center: [0.0, 1.2], radius: 0.15}  # [m], within the paper arms' reach
    stations: 12
    seconds: 240.0
    goal_dwell: [1.0, 1.5]  # [s] the hold at a station before the next goal
    widths: [0.01, 0.02, 0.05, 0.1]  # [m]
    dwell: 0.1  # [s] a trip ends at its first entry into the width kept this long
  # compensatory tracking: the contour's radius moves by a sum of sines of harmonics of
  # ``period`` (whole periods are analysed after ``run_in``), smaller above corner_hz
  tracking:
    period: 40.0  # [s]
    periods: 2
    run_in: 10.0  # [s]
    harmonics: [2, 3, 5, 7, 11, 17, 27, 41, 63, 97]  # 0.05-2.4 Hz
    amplitude: 0.02  # [m]
    corner_hz: 0.5
    high_ratio: 0.2
    phase_seed: 0
  # the master displaced by ``displacement`` [m] in 8 directions during a hold
  stiffness: {settle: 3.0, displacement: 0.002}
  # what people do: each judged figure's range and its source
  published:
    tremor_peak_hz:
      range: [6.0, 12.0]
      source: "Lakie, Vernooij, Osborne and Reynolds 2015 (J Physiol): physiological tremor of the outstretched hand peaks at 6-12 Hz"
    tremor_rms_hold_um:
      range: [20.0, 120.0]
      source: "Riviere, Rader and Khosla 1997: hand-held instrument tip, about 50 um RMS in the tremor band holding still"
    tremor_rms_moving_um:
      range: [50.0, 300.0]
      source: "Riviere, Rader and Khosla 1997: about 133 um RMS in the tremor band while moving"
    throughput_bits_s:
      range: [3.7, 4.9]
      source: "Soukoreff and MacKenzie 2004: the throughput of a mouse in ISO 9241-9 pointing studies, 3.7-4.9 bits/s"
    fitts_r2:
      range: [0.8, 1.0]
      source: "Soukoreff and MacKenzie 2004: Fitts' law fits of pointing studies have r^2 above 0.8, typically above 0.9"
    fitts_nominal_r2:
      range: [0.8, 1.0]
      source: "Fitts 1954; MacKenzie 1992: movement time against the nominal index log2(D/W + 1), r^2 above 0.8 in pointing studies"
    reaction_time_s:
      range: [0.15, 0.3]
      source: "Welford 1980; Kosinski 2013: simple visual reaction time 0.18-0.25 s; the movement's onset adds tens of milliseconds"
    crossover_rad_s:
      range: [2.0, 6.0]
      source: "McRuer and Jex 1967: the crossover frequency of manual tracking, about 3-5 rad/s for rate-like and 2-4 rad/s for acceleration-like controlled elements"
    phase_margin_deg:
      range: [10.0, 60.0]
      source: "McRuer and Jex 1967: phase margins of manual tracking, about 10-60 deg"
    tau_s:
      range: [0.1, 0.5]
      source: "McRuer and Jex 1967: the effective delay of the crossover model, about 0.1-0.3 s for rate-like and up to 0.5 s for acceleration-like elements"
    stiffness_N_m:
      range: [100.0, 1000.0]
      source: "Mussa-Ivaldi, Hogan and Bizzi 1985; Burdet et al. 2001: planar hand stiffness of 100-300 N/m relaxed (the presets' own source), up to several hundred when co-contracting"
    stiffness_ratio:
      range: [1.5, 6.0]
      source: "Mussa-Ivaldi, Hogan and Bizzi 1985: the stiffness ellipse is elongated, its axes about 2-4 to 1, the major one toward the shoulder"
