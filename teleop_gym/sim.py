"""The sampled-data haptic loop (SPEC 7): one loop, told once.

Each tick of ``dt_control`` (default 1 ms):

1. measure the plant at t_k (task-space positions and velocities, the forces);
2. the controller computes its output from the measurement its paper allows and
   updates its own states (integrals, target system, filters) once;
3. the output is held (zero-order hold) while the plant is integrated over the
   tick with fixed-step RK4, F_H(t) and F_E acting continuously inside the step;
4. the signals of SPEC 9 at t_k are logged.

The loop is a compiled kernel (:func:`run_ticks`) that runs any number of ticks;
Python calls it once per agent step or once per run.  A singular arm, a target
the arm cannot reach, a non-finite value or a runaway state stops the loop with
a status (:data:`STATUS_REASONS`) and leaves the last finite state in place.
"""

from __future__ import annotations

import numpy as np

from teleop_gym._jit import kernel
from teleop_gym.arms import forward_kinematics, jacobian
from teleop_gym.controllers.layout import (
    KIND_MIF,
    KIND_UMIF,
    O_E11,
    O_E12,
    O_FHAT,
    O_LIMITED,
    O_STATUS,
    O_T1,
    O_T2,
    O_TAU_MASTER,
    O_TAU_SLAVE,
    O_XI_D,
    O_XI_D_DOT,
    OUTPUT_SIZE,
    P_GAMMA,
    S_ELBOW_MASTER,
    S_ELBOW_SLAVE,
)
from teleop_gym.controllers.mif import mif_control
from teleop_gym.controllers.spsd import spsd_teleop_control
from teleop_gym.controllers.umif import umif_control
from teleop_gym.linalg import inverse2, matvec, transpose_matvec
from teleop_gym.plant import ENVIRONMENT_SIZE, HAND_SIZE, plant_step, received_forces

STATUS_OK, STATUS_SINGULAR, STATUS_NONFINITE, STATUS_UNREACHABLE, STATUS_RUNAWAY = 0, 1, 2, 3, 4
STATUS_REASONS = {
    STATUS_OK: "ok",
    STATUS_SINGULAR: "workspace_boundary",  # |sin q2| below the margin: J is (nearly) singular
    STATUS_NONFINITE: "non_finite",
    STATUS_UNREACHABLE: "target_unreachable",
    STATUS_RUNAWAY: "runaway",
}

LOG_COLUMNS = (
    "t",
    "xm_x",
    "xm_y",
    "xm_dot_x",
    "xm_dot_y",
    "xs_x",
    "xs_y",
    "xs_dot_x",
    "xs_dot_y",
    "xid_x",
    "xid_y",
    "xid_dot_x",
    "xid_dot_y",
    "e11_x",
    "e11_y",
    "e12_x",
    "e12_y",
    "T1_x",
    "T1_y",
    "T2_x",
    "T2_y",
    "tau_m1",
    "tau_m2",
    "tau_s1",
    "tau_s2",
    "FH_x",
    "FH_y",
    "FE_x",
    "FE_y",
    "Fhat_1",
    "Fhat_2",
    "Fhat_3",
    "Fhat_4",
    "Fbar_1",
    "Fbar_2",
    "Fbar_3",
    "Fbar_4",
    "P",
    "limited",
    "qm1",
    "qm2",
    "qs1",
    "qs2",
)
COLUMN = {name: i for i, name in enumerate(LOG_COLUMNS)}
LOG_WIDTH = len(LOG_COLUMNS)


@kernel
def _all_finite(values):
    for v in values.flat:
        if not np.isfinite(v):
            return False
    return True


@kernel
def run_ticks(
    kind,
    params,
    cstate,
    arm_master,
    arm_slave,
    y,
    t0,
    dt,
    substeps,
    hand,
    environment,
    force_scaling,
    singularity_margin,
    max_joint_speed,
    passivity,
    count,
    log,
):
    """Run up to ``count`` ticks from (y, t0); returns (ticks done, status).

    ``y`` and ``cstate`` are advanced in place (on a stop at tick k, ``y`` stays the
    finite state at t0 + k dt and ``log[k]`` may hold that tick's signals); ``passivity`` is
    ``[P, last power, has last]`` carried across calls; row k of ``log`` holds the
    signals at t0 + k dt.
    """
    out = np.zeros(OUTPUT_SIZE)
    tau_m = np.zeros(2)
    tau_s = np.zeros(2)
    for k in range(count):
        t = t0 + k * dt
        qm, qm_dot, qs, qs_dot = y[0:2], y[2:4], y[4:6], y[6:8]
        if abs(np.sin(qm[1])) < singularity_margin or abs(np.sin(qs[1])) < singularity_margin:
            return k, STATUS_SINGULAR
        jm = jacobian(arm_master, qm)
        js = jacobian(arm_slave, qs)
        xm, xs = forward_kinematics(arm_master, qm), forward_kinematics(arm_slave, qs)
        xm_dot, xs_dot = matvec(jm, qm_dot), matvec(js, qs_dot)
        fh, fe, f_master, f_slave = received_forces(
            y, t, arm_master, arm_slave, hand, environment, force_scaling
        )
        out[:] = 0.0
        if kind == KIND_MIF:
            mif_control(params, cstate, xm, xm_dot, xs, xs_dot, fh, fe, dt, out)
        elif kind == KIND_UMIF:
            umif_control(params, cstate, arm_master, arm_slave, qm, qm_dot, qs, qs_dot, dt, out)
        else:
            spsd_teleop_control(params, cstate, arm_master, arm_slave, qm, qs, fh, fe, dt, out)
        status = int(out[O_STATUS])
        if status != STATUS_OK:
            return k, status
        if kind == KIND_MIF or kind == KIND_UMIF:  # tau = J^T T
            tau_m = transpose_matvec(jm, out[O_T1 : O_T1 + 2])
            tau_s = transpose_matvec(js, out[O_T2 : O_T2 + 2])
        else:  # T = J^-T tau, for the log
            tau_m = out[O_TAU_MASTER : O_TAU_MASTER + 2].copy()
            tau_s = out[O_TAU_SLAVE : O_TAU_SLAVE + 2].copy()
            out[O_T1 : O_T1 + 2] = transpose_matvec(inverse2(jm), tau_m)
            out[O_T2 : O_T2 + 2] = transpose_matvec(inverse2(js), tau_s)
        if not _all_finite(out) or not _all_finite(tau_m) or not _all_finite(tau_s):
            return k, STATUS_NONFINITE
        power = xm_dot[0] * f_master[0] + xm_dot[1] * f_master[1]
        power += xs_dot[0] * f_slave[0] + xs_dot[1] * f_slave[1]
        if passivity[2] > 0.0:
            passivity[0] += 0.5 * dt * (passivity[1] + power)
        passivity[1] = power
        passivity[2] = 1.0
        row = log[k]
        row[0] = t
        row[1:3] = xm
        row[3:5] = xm_dot
        row[5:7] = xs
        row[7:9] = xs_dot
        row[9:11] = out[O_XI_D : O_XI_D + 2]
        row[11:13] = out[O_XI_D_DOT : O_XI_D_DOT + 2]
        row[13:15] = out[O_E11 : O_E11 + 2]
        row[15:17] = out[O_E12 : O_E12 + 2]
        row[17:19] = out[O_T1 : O_T1 + 2]
        row[19:21] = out[O_T2 : O_T2 + 2]
        row[21:23] = tau_m
        row[23:25] = tau_s
        row[25:27] = fh
        row[27:29] = fe
        row[29:33] = out[O_FHAT : O_FHAT + 4]
        row[33:35] = f_master + f_slave
        row[35:37] = -f_slave
        row[37] = passivity[0]
        row[38] = out[O_LIMITED]
        row[39:41] = qm
        row[41:43] = qs
        z = plant_step(
            y,
            t,
            dt,
            substeps,
            arm_master,
            arm_slave,
            tau_m,
            tau_s,
            hand,
            environment,
            force_scaling,
        )
        if not _all_finite(z):
            return k, STATUS_NONFINITE
        for i in (2, 3, 6, 7):
            if abs(z[i]) > max_joint_speed:
                return k, STATUS_RUNAWAY
        y[:] = z
    return count, STATUS_OK


class Simulation:
    """The coupled teleoperator under one controller: state, clocks and the loop.

    Build it with :func:`teleop_gym.build.build_simulation` from a config, or
    directly.  ``hand`` and ``environment`` are the force vectors of
    :mod:`teleop_gym.plant`; an operator or a world writes them between calls.
    """

    def __init__(
        self,
        arm_master,
        arm_slave,
        controller,
        *,
        dt_control=1e-3,
        plant_substeps=1,
        singularity_margin=0.05,
        max_joint_speed=50.0,
        initial_joints=None,
        target_start="paper",
        xi0=(0.0, 1.0),
        eta0=(1.0, 0.0),
        hand=None,
        environment=None,
    ):
        self.arm_master, self.arm_slave = arm_master, arm_slave
        self.controller = controller
        self.dt = float(dt_control)
        self.substeps = int(plant_substeps)
        self.singularity_margin = float(singularity_margin)
        self.max_joint_speed = float(max_joint_speed)
        self.initial_joints = np.asarray(
            initial_joints
            if initial_joints is not None
            else [np.pi / 3, np.pi / 2, 0, 0, np.pi / 4, np.pi / 2, 0, 0],
            dtype=np.float64,
        )
        if target_start not in ("paper", "aligned"):
            raise ValueError(f"target_start = {target_start!r}; allowed: ['aligned', 'paper']")
        self.target_start = target_start
        self.xi0, self.eta0 = np.asarray(xi0, float), np.asarray(eta0, float)
        self.hand = np.zeros(HAND_SIZE) if hand is None else np.asarray(hand, float).copy()
        self.environment = (
            np.zeros(ENVIRONMENT_SIZE)
            if environment is None
            else np.asarray(environment, float).copy()
        )
        self._arm_vectors = (arm_master.vector, arm_slave.vector)
        self.params = controller.parameter_vector()
        self.force_scaling = controller.force_scaling
        self.reset()

    # -- state ------------------------------------------------------------------------
    def reset(self, initial_joints=None) -> None:
        """Arms to their initial joints, target to its start, integrals to zero."""
        if initial_joints is not None:
            self.initial_joints = np.asarray(initial_joints, dtype=np.float64)
        self.y = self.initial_joints.copy()
        self.t = 0.0
        self.ticks = 0
        self.status = STATUS_OK
        self.passivity = np.zeros(3)
        if self.target_start == "aligned":  # SPEC 5a: e1(t0) = e1'(t0) = e2(t0) = 0
            xm, xm_dot = self.master_position(), self.master_velocity()
            field = self.controller.assist.field
            xi0 = xm
            eta0 = xm_dot - self.params[P_GAMMA] * field(xm)  # the gamma in force now
        else:
            xi0, eta0 = self.xi0, self.eta0
        self.cstate = self.controller.initial_state(xi0, eta0)
        self.cstate[S_ELBOW_MASTER] = 1.0 if np.sin(self.y[1]) >= 0 else -1.0
        self.cstate[S_ELBOW_SLAVE] = 1.0 if np.sin(self.y[5]) >= 0 else -1.0

    def master_position(self) -> np.ndarray:
        return forward_kinematics(self._arm_vectors[0], self.y[0:2])

    def slave_position(self) -> np.ndarray:
        return forward_kinematics(self._arm_vectors[1], self.y[4:6])

    def master_velocity(self) -> np.ndarray:
        return jacobian(self._arm_vectors[0], self.y[0:2]) @ self.y[2:4]

    def slave_velocity(self) -> np.ndarray:
        return jacobian(self._arm_vectors[1], self.y[4:6]) @ self.y[6:8]

    @property
    def reason(self) -> str:
        return STATUS_REASONS[self.status]

    # -- running ------------------------------------------------------------------------
    def advance(self, count: int, log: np.ndarray | None = None) -> int:
        """Run ``count`` ticks (fewer if the run stops); returns the ticks done.

        ``log``, if given, must be a (count, LOG_WIDTH) float array; its first rows
        receive the signals.  After a stop, ``status`` and ``reason`` say why and
        further calls do nothing.
        """
        if self.status != STATUS_OK:
            return 0
        if log is None:
            log = np.empty((count, LOG_WIDTH))
        done, status = run_ticks(
            self.controller.kind,
            self.params,
            self.cstate,
            self._arm_vectors[0],
            self._arm_vectors[1],
            self.y,
            self.t,
            self.dt,
            self.substeps,
            self.hand,
            self.environment,
            self.force_scaling,
            self.singularity_margin,
            self.max_joint_speed,
            self.passivity,
            count,
            log,
        )
        self.ticks += done
        self.t = self.ticks * self.dt
        self.status = int(status)
        return int(done)

    def run(self, duration: float) -> RunResult:
        """Run for ``duration`` seconds (or to a stop) and return the log."""
        count = int(round(duration / self.dt))
        log = np.empty((count, LOG_WIDTH))
        done = self.advance(count, log)
        return RunResult(log[:done].copy(), self.reason, self.t)


class RunResult:
    """A logged run: ``log`` (ticks x LOG_WIDTH, columns LOG_COLUMNS), how and when it ended."""

    def __init__(self, log: np.ndarray, reason: str, t_end: float):
        self.log, self.reason, self.t_end = log, reason, t_end

    def __getitem__(self, name: str) -> np.ndarray:
        return self.log[:, COLUMN[name]]

    def pair(self, prefix: str) -> np.ndarray:
        """(ticks, 2) for a vector signal such as ``xm``, ``e11``, ``T1``, ``FH``."""
        suffixes = ("1", "2") if prefix in ("tau_m", "tau_s", "qm", "qs") else ("_x", "_y")
        return self.log[:, [COLUMN[prefix + s] for s in suffixes]]

    @property
    def t(self) -> np.ndarray:
        return self.log[:, 0]
