# The goals human's populations against people (docs/reports/2026-12-24-population-vs-people.md):
# humans drawn from each population of configs/populations/goals.yaml through the
# experiments of human.yaml, each with its drawn physiology and the fixes of
# docs/human.md over it (a reaction time of its own delay, at least 0.15 s).
#   teleop-gym reproduce human-population --out out    (about 6 min, one core)
description: "the goals human's populations through the human-factors experiments of human.yaml"
kind: human
experiments:
  base: human  # its experiments, their settings and the published ranges
  presets: [default]
  variants: {}
  draws:
    - population: train
      count: 30
      seed: 2026
      reaction_floor: 0.15
      human: {stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
    - population: heldout
      count: 30
      seed: 2026
      reaction_floor: 0.15
      human: {stiffness_ratio: 3.0, goal_approach: 0.216, max_lead: 1.0}
