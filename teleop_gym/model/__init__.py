"""The physics, in compiled kernels: what the papers' equations say.

- ``arms``: the planar 2-link arms (dynamics, kinematics, the task-space model);
- ``plant``: the coupled master/slave plant, its RK4 step, the hand force law;
- ``contours``, ``velocity_field``: the contours and the velocity field;
- ``contour_task``: the contour task's geometry (features, progress);
- ``target``: the MIF and UMIF target systems;
- ``loop``: the sampled-data loop a controller binds its tick into, and its log;
- ``linalg``: the small matrix algebra the kernels do themselves;
- ``analysis``: run metrics over logged signals.

May import: core.
"""
