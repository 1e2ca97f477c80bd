# Enhanced physiological tremor (fatigue, caffeine, stress) on an otherwise average hand.
description: "tremor: the default operator with a 1 N tremor in the 8-12 Hz band"
sources:
  tremor: "Elble and Koller 1990; Elble 1996: enhanced physiological tremor keeps the 8-12 Hz band at several times the normal amplitude"
  tremor_band: "Elble and Koller 1990: physiological tremor 8-12 Hz"
human:
  tremor: 1.0
  tremor_band: [8.0, 12.0]
