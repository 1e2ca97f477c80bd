# A first-time operator.
description: "novice: long delay and lag, a compliant arm, more tremor, noise and drift, occasional intent changes"
sources:
  delay: "McRuer and Jex 1967: effective delay up to 0.25 s for untrained operators"
  lag: "McRuer crossover model: neuromuscular lag 0.1-0.2 s"
  stiffness: "Mussa-Ivaldi, Hogan, Bizzi 1985: relaxed hand stiffness of 100-300 N/m"
  damping: "Tsuji et al. 1995: arm endpoint damping 5-40 N s/m"
  tremor: "Elble and Koller 1990: physiological tremor 8-12 Hz"
  motor_noise: "Harris and Wolpert 1998; Jones, Hamilton, Wolpert 2002: coefficient of variation up to about 10 %"
  change_rate: "a choice: one hesitation, reversal or detour every 20 s on average"
human:
  delay: 0.22
  lag: 0.15
  stiffness: 150.0
  damping: 12.0
  max_force: 8.0
  tremor: 0.3
  motor_noise: 0.1
  drift: 0.008
  pace_spread: 0.2
  change_rate: 0.05
