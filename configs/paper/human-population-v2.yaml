# The goals human's populations, version 2 (configs/populations/goals-v2.yaml,
# AssistedGoal-v3's), against people: as human-population.yaml for version 1. Version 2
# draws the arm's ellipse and sets each human's reaction time to its own delay (at least
# 0.15 s) itself; the reaches take the iterative corrections of docs/human.md
# (`goal_approach`, with the intended point free to lead), the model of a human that
# moves the device to a target alone, as for version 1.
#   teleop-gym reproduce human-population-v2 --out out    (about 6 min, one core)
description: "the goals human's populations, version 2, through the human-factors experiments of human.yaml"
kind: human
experiments:
  base: human  # its experiments, their settings and the published ranges
  presets: [default]
  variants: {}
  draws:
    - population: train
      version: 2
      count: 30
      seed: 2026
      human: {goal_approach: 0.216, max_lead: 1.0}
    - population: heldout
      version: 2
      count: 30
      seed: 2026
      human: {goal_approach: 0.216, max_lead: 1.0}
