"""The sampled-data haptic loop as one compiled kernel, open to any controller.

Each tick of ``dt`` (docs/model.md section 7):

1. measure the plant at t_k (task-space positions and velocities, the forces);
2. the controller's *tick* computes its output from what its paper may measure
   and updates its own states (integrals, target system, filters) once;
3. the output is held (zero-order hold) while the plant is integrated over the
   tick with fixed-step RK4, F_H(t) and F_E acting continuously inside the step;
4. the signals at t_k are logged, one row of :data:`LOG_SIGNALS`.

:func:`make_loop` never names a controller: it binds the controller's tick into
one loop source.  A controller module compiles its own copy of the loop with one line,
``loop = make_loop(tick, "mif_loop")`` (see :mod:`teleop_gym.controllers.mif`),
so the copy is cached on disk like every other kernel.  The contract between the
two is the tick's signature and the output vector below.

The tick's signature (the loop hands it everything; the tick passes on to its
paper's kernel only what that paper may measure)::

    tick(params, state, arm_master, arm_slave, y, meas, dt, out)

``y`` is the plant's joint state ``[qm, qm', qs, qs']``; ``meas`` the measurement
at t_k (:func:`measured` unpacks it: xm, xm', xs, xs', the Jacobians, F_H, F_E).

It must write into ``out`` (zeroed before each tick): both arms' joint torques
and task-space forces, the target's position and velocity, the errors e11, e12,
a status (0 = ok, else one of :data:`STATUS_REASONS`) and its extra log signals.
"""

from __future__ import annotations

import types

import numpy as np
from numba import prange

from teleop_gym.core.jit import kernel, parallel_kernel
from teleop_gym.model.arms import arm_trig, fk_trig, jacobian_trig
from teleop_gym.model.linalg import inverse2, transpose_matvec
from teleop_gym.model.plant import PLANT_WORK_SIZE, check_vectors, forces_trig, plant_step_into

# -- the controller's output vector, written every tick --------------------------------
O_TAU_MASTER, O_TAU_SLAVE, O_T1, O_T2 = 0, 2, 4, 6
O_XI_D, O_XI_D_DOT, O_E11, O_E12 = 8, 10, 12, 14
O_STATUS = 16
O_EXTRA = 17  # the controller's extra log signals (Controller.log_signals), in order
MAX_EXTRA = 8
OUTPUT_SIZE = O_EXTRA + MAX_EXTRA

# -- the measurement the loop hands the tick (the tick passes on what its paper allows)
M_XM, M_XM_DOT, M_XS, M_XS_DOT = 0, 2, 4, 6  # task-space positions [m], velocities [m/s]
M_JM, M_JS = 8, 12  # the arms' Jacobians, row-major 2x2
M_FH, M_FE = 16, 18  # the physical F_H, F_E [N]
M_F_MASTER, M_F_SLAVE = 20, 22  # what each arm receives (the paper's scaling, if any)
M_WORK = 24  # the loop's own work space: the next state (8), the RK4 stages
M_CONTROL_WORK = M_WORK + 8 + PLANT_WORK_SIZE  # a controller's tick's work space
CONTROL_WORK_SIZE = 168  # UMIF's vectors and its target's stages
MEAS_SIZE = M_CONTROL_WORK + CONTROL_WORK_SIZE

STATUS_OK, STATUS_SINGULAR, STATUS_NONFINITE, STATUS_UNREACHABLE, STATUS_RUNAWAY = 0, 1, 2, 3, 4
STATUS_REASONS = {
    STATUS_OK: "ok",
    STATUS_SINGULAR: "workspace_boundary",  # |sin q2| below the margin: J is (nearly) singular
    STATUS_NONFINITE: "non_finite",
    STATUS_UNREACHABLE: "target_unreachable",
    STATUS_RUNAWAY: "runaway",
}

# -- the log: one table of signals, (name, column names) --------------------------------
LOG_SIGNALS = (
    ("t", ("t",)),
    ("xm", ("xm_x", "xm_y")),
    ("xm_dot", ("xm_dot_x", "xm_dot_y")),
    ("xs", ("xs_x", "xs_y")),
    ("xs_dot", ("xs_dot_x", "xs_dot_y")),
    ("xid", ("xid_x", "xid_y")),
    ("xid_dot", ("xid_dot_x", "xid_dot_y")),
    ("e11", ("e11_x", "e11_y")),
    ("e12", ("e12_x", "e12_y")),
    ("T1", ("T1_x", "T1_y")),
    ("T2", ("T2_x", "T2_y")),
    ("tau_m", ("tau_m1", "tau_m2")),
    ("tau_s", ("tau_s1", "tau_s2")),
    ("FH", ("FH_x", "FH_y")),
    ("FE", ("FE_x", "FE_y")),
    ("Fbar", ("Fbar_1", "Fbar_2", "Fbar_3", "Fbar_4")),
    ("P", ("P",)),
    ("qm", ("qm1", "qm2")),
    ("qs", ("qs1", "qs2")),
)


def _offsets(signals) -> dict[str, int]:
    offsets, at = {}, 0
    for name, columns in signals:
        offsets[name] = at
        at += len(columns)
    return offsets


OFFSET = _offsets(LOG_SIGNALS)
BASE_COLUMNS: tuple[str, ...] = tuple(c for _, columns in LOG_SIGNALS for c in columns)
BASE_WIDTH = len(BASE_COLUMNS)
# module constants the kernel reads (numba freezes globals at compile time)
L_T, L_XM, L_XM_DOT, L_XS, L_XS_DOT = (OFFSET[k] for k in ("t", "xm", "xm_dot", "xs", "xs_dot"))
L_XID, L_XID_DOT, L_E11, L_E12 = (OFFSET[k] for k in ("xid", "xid_dot", "e11", "e12"))
L_T1, L_T2, L_TAU_M, L_TAU_S = (OFFSET[k] for k in ("T1", "T2", "tau_m", "tau_s"))
L_FH, L_FE, L_FBAR, L_P, L_QM, L_QS = (OFFSET[k] for k in ("FH", "FE", "Fbar", "P", "qm", "qs"))


def log_columns(extra: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The columns of a log: the base signals, then a controller's extra signals."""
    if len(extra) > MAX_EXTRA:
        raise ValueError(f"a controller may log at most {MAX_EXTRA} extra signals, got {extra}")
    return BASE_COLUMNS + tuple(extra)


@kernel(inline=True)
def _all_finite(values):
    for v in values.flat:
        if not np.isfinite(v):
            return False
    return True


@kernel(inline=True)
def measure(y, t, arm_master, arm_slave, hand, force_law, force_scaling, margin, meas, out):
    """The measurement at t_k into ``meas`` (and ``out`` zeroed); a status."""
    if abs(np.sin(y[1])) < margin or abs(np.sin(y[5])) < margin:
        return STATUS_SINGULAR
    check_vectors(hand, force_law)
    tm = arm_trig(y[0], y[1])
    ts = arm_trig(y[4], y[5])
    meas[M_XM], meas[M_XM + 1] = fk_trig(arm_master, tm)
    meas[M_XS], meas[M_XS + 1] = fk_trig(arm_slave, ts)
    jm = jacobian_trig(arm_master, tm)
    js = jacobian_trig(arm_slave, ts)
    meas[M_XM_DOT] = 0.0 + jm[0] * y[2] + jm[1] * y[3]
    meas[M_XM_DOT + 1] = 0.0 + jm[2] * y[2] + jm[3] * y[3]
    meas[M_XS_DOT] = 0.0 + js[0] * y[6] + js[1] * y[7]
    meas[M_XS_DOT + 1] = 0.0 + js[2] * y[6] + js[3] * y[7]
    for i in range(4):
        meas[M_JM + i] = jm[i]
        meas[M_JS + i] = js[i]
    f = forces_trig(y, t, arm_master, arm_slave, hand, force_law, force_scaling, tm, ts)
    meas[M_FH], meas[M_FH + 1], meas[M_FE], meas[M_FE + 1] = f[0], f[1], f[2], f[3]
    meas[M_F_MASTER], meas[M_F_MASTER + 1] = f[4], f[5]
    meas[M_F_SLAVE], meas[M_F_SLAVE + 1] = f[6], f[7]
    out[:] = 0.0
    return STATUS_OK


@kernel(inline=True)
def measured(meas):
    """(xm, xm', xs, xs', Jm, Js, F_H, F_E) of a measurement, for a controller's tick."""
    return (
        meas[M_XM : M_XM + 2],
        meas[M_XM_DOT : M_XM_DOT + 2],
        meas[M_XS : M_XS + 2],
        meas[M_XS_DOT : M_XS_DOT + 2],
        meas[M_JM : M_JM + 4].reshape(2, 2),
        meas[M_JS : M_JS + 4].reshape(2, 2),
        meas[M_FH : M_FH + 2],
        meas[M_FE : M_FE + 2],
    )


@kernel(inline=True)
def finish_tick(
    k,
    t,
    y,
    dt,
    substeps,
    arm_master,
    arm_slave,
    hand,
    force_law,
    force_scaling,
    max_joint_speed,
    passivity,
    meas,
    out,
    log,
):
    """After the controller's tick: check its output, log row k, integrate the plant."""
    status = int(out[O_STATUS])
    if status != STATUS_OK:
        return status
    if not _all_finite(out):
        return STATUS_NONFINITE
    # element by element, into preallocated rows: the hot path allocates nothing
    power = meas[M_XM_DOT] * meas[M_F_MASTER] + meas[M_XM_DOT + 1] * meas[M_F_MASTER + 1]
    power += meas[M_XS_DOT] * meas[M_F_SLAVE] + meas[M_XS_DOT + 1] * meas[M_F_SLAVE + 1]
    if passivity[2] > 0.0:
        passivity[0] += 0.5 * dt * (passivity[1] + power)
    passivity[1] = power
    passivity[2] = 1.0
    row = log[k]
    row[L_T] = t
    for i in range(2):
        row[L_XM + i] = meas[M_XM + i]
        row[L_XM_DOT + i] = meas[M_XM_DOT + i]
        row[L_XS + i] = meas[M_XS + i]
        row[L_XS_DOT + i] = meas[M_XS_DOT + i]
        row[L_XID + i] = out[O_XI_D + i]
        row[L_XID_DOT + i] = out[O_XI_D_DOT + i]
        row[L_E11 + i] = out[O_E11 + i]
        row[L_E12 + i] = out[O_E12 + i]
        row[L_T1 + i] = out[O_T1 + i]
        row[L_T2 + i] = out[O_T2 + i]
        row[L_TAU_M + i] = out[O_TAU_MASTER + i]
        row[L_TAU_S + i] = out[O_TAU_SLAVE + i]
        row[L_FH + i] = meas[M_FH + i]
        row[L_FE + i] = meas[M_FE + i]
        row[L_FBAR + i] = meas[M_F_MASTER + i] + meas[M_F_SLAVE + i]
        row[L_FBAR + 2 + i] = -meas[M_F_SLAVE + i]
        row[L_QM + i] = y[i]
        row[L_QS + i] = y[4 + i]
    row[L_P] = passivity[0]
    for i in range(log.shape[1] - BASE_WIDTH):
        row[BASE_WIDTH + i] = out[O_EXTRA + i]
    z = meas[M_WORK : M_WORK + 8]  # the next state, computed beside y
    for i in range(8):
        z[i] = y[i]
    plant_step_into(
        z,
        t,
        dt,
        substeps,
        arm_master,
        arm_slave,
        out[O_TAU_MASTER : O_TAU_MASTER + 2],
        out[O_TAU_SLAVE : O_TAU_SLAVE + 2],
        hand,
        force_law,
        force_scaling,
        meas[M_WORK + 8 : M_WORK + 8 + PLANT_WORK_SIZE],
    )
    if not _all_finite(z):
        return STATUS_NONFINITE
    for i in (2, 3, 6, 7):
        if abs(z[i]) > max_joint_speed:
            return STATUS_RUNAWAY
    for i in range(8):
        y[i] = z[i]
    return STATUS_OK


def _loop(
    params,
    cstate,
    arm_master,
    arm_slave,
    y,
    t0,
    dt,
    substeps,
    hand,
    force_law,
    force_scaling,
    singularity_margin,
    max_joint_speed,
    passivity,
    count,
    log,
    meas,
    out,
):
    """Run up to ``count`` ticks from (y, t0) with the controller's ``tick``;
    returns (ticks done, status).

    ``y`` and ``cstate`` are advanced in place (on a stop at tick k, ``y`` stays the
    finite state at t0 + k dt and ``log[k]`` may hold that tick's signals);
    ``passivity`` is ``[P, last power, has last]`` carried across calls; row k of
    ``log`` holds the signals at t0 + k dt.  The caller guarantees ``log`` has
    ``count`` rows of ``BASE_WIDTH`` + the controller's extra columns, and hands in
    the work arrays ``meas`` (MEAS_SIZE) and ``out`` (OUTPUT_SIZE).
    """
    for k in range(count):
        t = t0 + k * dt
        status = measure(
            y,
            t,
            arm_master,
            arm_slave,
            hand,
            force_law,
            force_scaling,
            singularity_margin,
            meas,
            out,
        )
        if status != STATUS_OK:
            return k, status
        tick(params, cstate, arm_master, arm_slave, y, meas, dt, out)  # noqa: F821 (bound)
        status = finish_tick(
            k,
            t,
            y,
            dt,
            substeps,
            arm_master,
            arm_slave,
            hand,
            force_law,
            force_scaling,
            max_joint_speed,
            passivity,
            meas,
            out,
            log,
        )
        if status != STATUS_OK:
            return k, status
    return count, STATUS_OK


def make_loop(tick, name: str, cache: bool = True):
    """The loop compiled with ``tick`` bound as its controller, named ``name``.

    One source (:func:`_loop`), one compiled copy per controller: the copy sees
    ``tick`` as a global, so numba calls it directly (and may inline it) and caches
    the copy on disk under its own name.  ``cache=False`` for a tick defined outside
    the package (the package's cache folder is keyed by the package's sources only).
    """
    return kernel(bind(_loop, name, tick=tick), cache=cache)


def bind(source, name: str, **names):
    """``source`` as a new function ``name`` that sees ``names`` as its globals (so that
    numba calls them directly and caches the copy under its own name)."""
    bound = types.FunctionType(source.__code__, {**source.__globals__, **names}, name)
    bound.__qualname__ = name
    bound.__doc__ = source.__doc__
    bound.__module__ = source.__module__
    return bound


_DERIVED: dict = {}


def derived_loop(loop, suffix: str, make):
    """``make(loop, name)``, a copy of a controller's compiled ``loop`` bound into
    another source (the vector env's batch, a pymunk scene's loop), made once per
    process and named after the loop with ``suffix``."""
    key = (loop, suffix)
    if key not in _DERIVED:
        name = getattr(getattr(loop, "py_func", loop), "__name__", "loop") + suffix
        _DERIVED[key] = make(loop, name)
    return _DERIVED[key]


def _batch(
    params,
    cstate,
    arm_master,
    arm_slave,
    y,
    t0,
    dt,
    substeps,
    hand,
    force_law,
    force_scaling,
    singularity_margin,
    max_joint_speed,
    passivity,
    counts,
    logs,
    meas,
    out,
    done,
    status,
):
    """The loop of ``counts[i]`` ticks for every simulation i of a batch (row i of each
    stacked array), the simulations on as many threads as there are cores; (ticks
    done, status) into ``done[i]``, ``status[i]``. Each row runs exactly the single
    simulation's loop, so a batch equals its simulations run one by one."""
    for i in prange(y.shape[0]):
        done[i], status[i] = loop(  # noqa: F821 (bound by make_batch_loop)
            params[i],
            cstate[i],
            arm_master,
            arm_slave,
            y[i],
            t0[i],
            dt,
            substeps,
            hand[i],
            force_law[i],
            force_scaling,
            singularity_margin,
            max_joint_speed,
            passivity[i],
            counts[i],
            logs[i],
            meas[i],
            out[i],
        )


def make_batch_loop(loop, name: str, cache: bool = True):
    """:func:`_batch` compiled with a controller's ``loop`` bound (as :func:`make_loop`
    binds a tick), for the native vector environment."""
    return parallel_kernel(bind(_batch, name, loop=loop), cache=cache)


@kernel(inline=True)
def control_work(meas):
    """The work space (CONTROL_WORK_SIZE) a controller's tick may use, in ``meas``."""
    return meas[M_CONTROL_WORK : M_CONTROL_WORK + CONTROL_WORK_SIZE]


@kernel(inline=True)
def joint_torques_from_task_forces(out, jm, js):
    """tau = J^T T for both arms, from the task forces T1, T2 already in ``out``
    (:func:`teleop_gym.model.linalg.transpose_matvec`'s sums, element by element)."""
    for j in range(2):
        out[O_TAU_MASTER + j] = 0.0 + jm[0, j] * out[O_T1] + jm[1, j] * out[O_T1 + 1]
        out[O_TAU_SLAVE + j] = 0.0 + js[0, j] * out[O_T2] + js[1, j] * out[O_T2 + 1]


@kernel
def task_forces_from_joint_torques(out, jm, js):
    """T = J^-T tau for both arms (for the log), from the torques already in ``out``."""
    out[O_T1 : O_T1 + 2] = transpose_matvec(inverse2(jm), out[O_TAU_MASTER : O_TAU_MASTER + 2])
    out[O_T2 : O_T2 + 2] = transpose_matvec(inverse2(js), out[O_TAU_SLAVE : O_TAU_SLAVE + 2])
