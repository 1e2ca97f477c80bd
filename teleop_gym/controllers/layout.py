"""Index layout of the parameter and state vectors of the controller kernels.

Controller classes fill these arrays by name and kernels read them by index;
nothing outside ``teleop_gym.controllers`` uses the numbers (the simulator goes
through :class:`~teleop_gym.controllers.base.Controller` methods).  The output
vector that a controller's tick writes for the loop is laid out in
:mod:`teleop_gym.model.loop`.
"""

# controller parameter vector
P_KS, P_BETA, P_ALPHA1, P_ALPHA2, P_GAMMA = 0, 1, 2, 3, 4
P_MASS, P_DAMPING, P_STIFFNESS, P_TARGET_INPUT, P_SUBSTEP = 5, 6, 7, 8, 9
P_FIELD = 10  # 11 entries (FIELD_SIZE): the field vector of teleop_gym.model.velocity_field
P_SPSD = 21  # 16 entries: the SP-SD+ vector below
P_MAX_JOINT_VELOCITY, P_MAX_JOINT_ACCELERATION = 37, 38
P_TARGET_FORCE = 39  # 2 entries: an additive force on the target system's input [N]
P_PROPAGATOR = 41  # 18 entries: the linear target's tick map (teleop_gym.model.target), kept
PARAMETER_SIZE = 59

# SP-SD+ vector (relative to its start)
SP_FAMILY, SP_K1, SP_K2, SP_A, SP_B, SP_M1, SP_M2, SP_LINEAR, SP_TORQUE = (
    0,
    1,
    3,
    5,
    7,
    9,
    11,
    13,
    14,
)
SPSD_SIZE = 16

# controller state vector
S_TARGET = 0  # [xi_d (n), eta_d (n), lam_d (n)], n <= 4
S_INT_E2, S_INT_SGN, S_E2_PREV, S_SGN_PREV, S_E2_0 = 12, 16, 20, 24, 28
S_STARTED, S_FHAT, S_QC_MASTER, S_QC_SLAVE = 32, 33, 37, 39
S_LIMITED, S_ELBOW_MASTER, S_ELBOW_SLAVE = 41, 42, 43
S_FE_REMOTE = 44  # 2 entries: UMIF per arm, the slave's F_E estimate its master target uses
S_REF_PREV = 46  # 2 entries: UMIF per arm, the slave's reference velocity at the last tick
STATE_SIZE = 48

# target_input values (UMIF); TARGET_PER_ARM: estimated forces from each arm's own
# observer (gains.umif.observer: per_arm, docs/model.md 5b)
TARGET_COUPLED, TARGET_ESTIMATED_FORCES, TARGET_PER_ARM = 0.0, 1.0, 2.0
