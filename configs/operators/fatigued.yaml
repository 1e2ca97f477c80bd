# An operator tiring over the episode.
description: "fatigued: the arm's stiffness, damping and force limit decay to 40 % with a 10 s time constant"
sources:
  fatigue_time: "Enoka and Duchateau 2008: maximal force falls within tens of seconds of sustained effort; 10 s is a choice for a 20 s episode"
  fatigue_floor: "a choice: 40 % of the fresh gains and force limit"
  delay: "McRuer and Jex 1967: reaction delay lengthens with fatigue; 0.18 s is within the 0.1-0.25 s range"
human:
  fatigue_time: 10.0
  fatigue_floor: 0.4
  delay: 0.18
