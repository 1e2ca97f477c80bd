# The operator's task under UMIF (force reflection, no force sensor) with a wall at
# the top of the circle to slide along.
id: TeleopGym/ContourFollowing-v2
config:
  controller: umif
  world: {type: wall}
  contour: {pace: 0.2}
