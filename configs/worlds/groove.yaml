# A channel along the task contour: walls inside and outside the path, so that
# contour following becomes physical guidance. The proxy (radius 0.02 m) has
# 0.01 m of clearance on each side when the slave is on the contour.
description: "circular (contour-shaped) groove along the task path"
shapes:
  - {type: groove, clearance: 0.01, wall_radius: 0.01, segments: 180, friction: 0.2}
