# A flat horizontal surface just above the top of the paper circle: at (0, 1) the
# proxy touches it; push up (+y) to press, move along x to slide.
description: "flat wall at y = 1.03 m (proxy surface at y = 1.0 m touches it)"
shapes:
  - {type: segment, a: [-2.0, 1.03], b: [2.0, 1.03], radius: 0.01, friction: 0.3}
