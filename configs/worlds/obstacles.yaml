# Static discs near the path: each grazes the contour so that the proxy, moving
# along it, has to be guided around.
description: "four static discs grazing the task contour"
shapes:
  - {type: disc, phase: 0.7854, offset: 0.08, radius: 0.07}
  - {type: disc, phase: 2.3562, offset: -0.08, radius: 0.07}
  - {type: disc, phase: 3.9270, offset: 0.08, radius: 0.07}
  - {type: disc, phase: 5.4978, offset: -0.08, radius: 0.07}
