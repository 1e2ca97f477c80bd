# A clockwise ellipse with the assist half on, started at a random point.
id: TeleopGym/ContourFollowing-v2
config:
  contour: {shape: ellipse, a: 1.2, b: 0.8, direction: -1.0, start_phase: 0.0}
  velocity_field: {gamma: 0.5}
  randomize: {enabled: true, start_phase: 0.5, offset: 0.01}
