# A movable puck on the contour ahead of the start (counter-clockwise from the
# top), with viscous floor friction, to be pushed around the circle.
description: "a movable puck on the task contour"
shapes:
  - {type: puck, phase: 1.9, offset: 0.0, radius: 0.05, mass: 0.2, friction: 0.3,
     floor_damping: 2.0}
