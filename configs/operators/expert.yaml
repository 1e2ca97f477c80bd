# A trained, attentive operator.
description: "expert: short delay and lag, a stiff, well-damped arm, little tremor and noise"
sources:
  delay: "McRuer and Jex 1967 (crossover model): effective delay 0.1-0.2 s; trained operators at the low end"
  lag: "McRuer crossover model: neuromuscular lag about 0.1 s"
  stiffness: "Mussa-Ivaldi, Hogan, Bizzi 1985; Burdet et al. 2001: hand stiffness 300-800 N/m, higher when co-contracting"
  damping: "Tsuji et al. 1995: arm endpoint damping 5-40 N s/m"
  tremor: "Elble and Koller 1990: physiological tremor 8-12 Hz, force amplitude of a tenth of a newton"
  motor_noise: "Jones, Hamilton, Wolpert 2002: force standard deviation about 2-5 % of the force"
human:
  delay: 0.12
  lag: 0.08
  stiffness: 500.0
  damping: 30.0
  max_force: 15.0
  tremor: 0.1
  motor_noise: 0.03
  drift: 0.002
  pace_spread: 0.05
