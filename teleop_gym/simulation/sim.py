"""The simulator: the coupled teleoperator under one controller, in one world.

:class:`Simulation` holds the plant's state, the controller's parameters and
state, the world that supplies F_E and the hand source that supplies F_H, and
runs the compiled loop of :mod:`teleop_gym.model.loop` (docs/model.md section 7).
Everything else talks to it through methods: ``set_hand_force``,
``set_gamma``, ``set_target_force``, ``target_position``, ``joint_positions``,
``last_row`` and the named columns of its log.  A singular arm, a target the arm
cannot reach, a non-finite value or a runaway state stops the loop with a reason
(:data:`~teleop_gym.model.loop.STATUS_REASONS`) and leaves the last finite state in place.

Build one from a config with :func:`teleop_gym.simulation.build.build`.
"""

from __future__ import annotations

from itertools import repeat
from operator import is_

import numpy as np

from teleop_gym.model.arms import forward_kinematics, jacobian
from teleop_gym.model.loop import (
    BASE_COLUMNS,
    MEAS_SIZE,
    OUTPUT_SIZE,
    STATUS_OK,
    STATUS_REASONS,
    log_columns,
)
from teleop_gym.model.plant import FORCE_LAW_SIZE, HAND_SIZE

COLUMN = {name: i for i, name in enumerate(BASE_COLUMNS)}  # the base columns, every log
LOG_WIDTH = len(BASE_COLUMNS)
TARGET_STARTS = ("given", "aligned")


def _pair_columns(prefix: str) -> tuple[str, str]:
    if prefix in ("tau_m", "tau_s", "qm", "qs"):
        return prefix + "1", prefix + "2"
    return prefix + "_x", prefix + "_y"


class Simulation:
    """The coupled teleoperator: state, clocks, world, hand source and the loop.

    ``world`` is a :class:`teleop_gym.world.World` (free space if None); ``operator``
    a hand source of :mod:`teleop_gym.operators` that :meth:`run` consults every
    ``operator_period`` seconds (an environment's agent takes its place).
    ``target_start`` is ``given`` (``xi0``, ``eta0``) or ``aligned`` (the measured
    master state, docs/model.md section 5a).

    :param arm_master: the master arm (:class:`teleop_gym.model.arms.ArmModel`)
    :param arm_slave: the slave arm
    :param controller: a controller of :data:`teleop_gym.controllers.CONTROLLERS`
    :param world: what the slave touches, F_E (free space if None)
    :param operator: the hand source, F_H (None: set by :meth:`set_hand` or an agent)
    :param task: the contour task the operator reads (a contour's features and pace)
    :param dt_control: [s] the control tick (zero-order hold between ticks)
    :param operator_period: [s] how often :meth:`run` asks the operator for its hand
    :param plant_substeps: RK4 steps of the plant a tick
    :param singularity_margin: the run stops where ``|sin q2|`` falls below it
    :param max_joint_speed: [rad/s] a faster joint ends the run as a runaway
    :param initial_joints: ``[qm, qm', qs, qs']`` at reset (8 entries)
    :param target_start: ``given`` or ``aligned`` (above)
    :param xi0: [m] the target system's start position (``given``)
    :param eta0: [m/s] its start velocity (``given``)
    :param channel: the network between the sites (None or a perfect one: one computer)
    """

    def __init__(
        self,
        arm_master,
        arm_slave,
        controller,
        world=None,
        *,
        operator=None,
        task=None,
        dt_control=1e-3,
        operator_period=0.02,
        plant_substeps=1,
        singularity_margin=0.05,
        max_joint_speed=50.0,
        initial_joints=None,
        target_start="given",
        xi0=(0.0, 1.0),
        eta0=(1.0, 0.0),
        channel=None,
    ):
        from teleop_gym.world import FreeSpace

        self.arm_master, self.arm_slave = arm_master, arm_slave
        self.controller = controller
        self.world = world if world is not None else FreeSpace()
        self.operator, self.task = operator, task
        self.dt = float(dt_control)
        self.operator_period = float(operator_period)
        self.substeps = int(plant_substeps)
        self.singularity_margin = float(singularity_margin)
        self.max_joint_speed = float(max_joint_speed)
        self.initial_joints = np.asarray(
            initial_joints
            if initial_joints is not None
            else [np.pi / 3, np.pi / 2, 0, 0, np.pi / 4, np.pi / 2, 0, 0],
            dtype=np.float64,
        )
        if target_start not in TARGET_STARTS:
            raise ValueError(f"target_start = {target_start!r}; allowed: {list(TARGET_STARTS)}")
        self.target_start = target_start
        self.xi0, self.eta0 = np.asarray(xi0, float), np.asarray(eta0, float)
        self.hand = np.zeros(HAND_SIZE)
        self.force_law = np.zeros(FORCE_LAW_SIZE)
        self._arm_vectors = (arm_master.vector, arm_slave.vector)
        self.params = controller.parameter_vector()
        # the channel between the sites (docs/model.md 10): the two-site loop where it
        # is not perfect, else the one-computer loop
        self.channel = channel if channel is not None and channel.active else None
        if self.channel is not None:
            self.channel.check(controller, self.dt)
            self.params = np.concatenate(
                [self.params, self.channel.parameter_vector(controller, self.dt)]
            )
        self.force_scaling = controller.force_scaling
        self.columns = log_columns(controller.log_signals)
        self.column = {name: i for i, name in enumerate(self.columns)}
        self._held_map = self._held_columns() if self.channel is not None else None
        self._signal_first: dict[str, int] = {}  # a signal's first column (signal())
        self.log_width = len(self.columns)
        self._meas, self._out = np.zeros(MEAS_SIZE), np.zeros(OUTPUT_SIZE)  # the loop's work
        self.reset()

    # -- state ------------------------------------------------------------------------
    def reset(self, initial_joints=None, rng: np.random.Generator | None = None) -> None:
        """Arms to their initial joints, target to its start, integrals to zero, the
        world rebuilt about the slave (with ``rng``), the hand source reset."""
        if initial_joints is not None:
            self.initial_joints = np.asarray(initial_joints, dtype=np.float64)
        self.y = self.initial_joints.copy()
        self.t = 0.0
        self.ticks = 0
        self.status = STATUS_OK
        self.passivity = np.zeros(3)
        if self.target_start == "aligned":  # docs/model.md 5a: e1(t0) = e1'(t0) = e2(t0) = 0
            xm, xm_dot = self.master_position(), self.master_velocity()
            xi0 = xm
            eta0 = xm_dot - self.field_velocity(xm)  # the field and gains in force now
        else:
            xi0, eta0 = self.xi0, self.eta0
        self.cstate = self.controller.initial_state(xi0, eta0, self.y)
        self.world.reset(rng, start=self.slave_position())
        if self.operator is not None:
            self.operator.reset(rng if rng is not None else np.random.default_rng(0), self.task)
            if self.operator.static:
                self.hand[:] = self.operator.hand_vector(None)
        if self.channel is not None:  # its draws after every other's: the rest unchanged
            self.cstate = self.channel.initial_state(self.cstate, self.dt, rng)
        self.last_row = self._initial_row()

    def _initial_row(self) -> np.ndarray:
        """A log row at t = 0 before any tick: positions, target, the world's F_E."""
        row = np.zeros(self.log_width)
        c = self.column
        row[[c["xm_x"], c["xm_y"]]] = self.master_position()
        row[[c["xs_x"], c["xs_y"]]] = self.slave_position()
        row[[c["xid_x"], c["xid_y"]]] = self.target_position()
        row[[c["FE_x"], c["FE_y"]]] = self.world.force(self.slave_position(), np.zeros(2))
        return row

    # -- named access -------------------------------------------------------------------
    def set_hand_force(self, force) -> None:
        """Hold the hand force F_H [N] on the master from the next tick on."""
        self.hand[:] = 0.0
        self.hand[0:2] = force

    def set_hand(self, vector) -> None:
        """The full hand vector ``[h0, hs, hc, omega]`` of :mod:`teleop_gym.model.plant`."""
        self.hand[:] = vector

    @property
    def gamma(self) -> float:
        """The blend of the velocity field in force."""
        return self.controller.gamma(self.params)

    def set_gamma(self, gamma: float) -> None:
        self.controller.set_gamma(self.params, gamma)

    def set_field_gains(self, normal: float, tangential: float) -> None:
        """Scale the velocity field's pull onto the contour (``normal`` in [0, 1]) and
        its drive along it (``tangential`` in [-1, 1], negative: the other way round)."""
        self.controller.set_field_gains(self.params, normal, tangential)

    def field_velocity(self, p) -> np.ndarray:
        """gamma phi(p) [m/s]: the velocity field in force (its gains as set) at p."""
        return self.controller.field_velocity(self.params, p)

    def set_target_force(self, force) -> None:
        """An additive force [N] on the target system's input (an assistant's lever)."""
        self.controller.set_target_force(self.params, force)

    @property
    def loop(self):
        """The compiled loop: the controller's, or its two sites over the channel."""
        if self.channel is None:
            return self.controller.loop
        from teleop_gym.channel.sites import channel_loop

        return channel_loop(self.controller.loop)

    def set_channel_delay(self, seconds: float) -> None:
        """The channel's one-way delay from the next tick on (at most the channel's
        configured ``delay``: its ring holds no longer)."""
        if self.channel is None:
            raise ValueError("set_channel_delay needs a channel: configure channel.delay")
        self.channel.set_delay(self.params, float(seconds), self.dt)

    def master_site_view(self, row: np.ndarray) -> tuple[np.ndarray, int]:
        """``row`` as the master site knows it, and the tick its news of the slave was
        sent at (-1: the start's handshake): the slave's position, velocity and F_E from
        the packet the master site holds (docs/model.md 10). Without a channel: the row
        itself, of the last tick."""
        if self.channel is None:
            return row, self.ticks - 1
        if self.ticks == 0:  # before the first tick: the start, which both sites know
            return row, -1
        sent, packet = self.channel.held_packet(self.cstate, self.dt, "back")
        view = row.copy()
        columns, entries = self._held_map
        view[columns] = packet[entries]
        return view, sent

    def _held_columns(self) -> tuple[np.ndarray, np.ndarray]:
        """The log's columns of the slave's position, velocity and F_E, and the packet's
        entries that the master site holds of them (made with the columns)."""
        from teleop_gym.channel.indices import K_F, K_X, K_XD

        c = self.column
        names = ("xs_x", "xs_y", "xs_dot_x", "xs_dot_y", "FE_x", "FE_y")
        entries = (K_X, K_X + 1, K_XD, K_XD + 1, K_F, K_F + 1)
        return np.array([c[n] for n in names]), np.array(entries)

    def channel_metrics(self) -> dict:
        """What the channel did in this episode (:meth:`teleop_gym.channel.Channel.metrics`);
        empty without two sites."""
        if self.channel is None:
            return {}
        return self.channel.metrics(self.cstate, self.dt)

    def target_position(self) -> np.ndarray:
        """xi_d (master part) [m] now."""
        return self.controller.target_position(self.cstate)

    def joint_positions(self) -> tuple[np.ndarray, np.ndarray]:
        """(qm, qs) [rad] now."""
        return self.y[0:2].copy(), self.y[4:6].copy()

    def master_position(self) -> np.ndarray:
        return forward_kinematics(self._arm_vectors[0], self.y[0:2])

    def slave_position(self) -> np.ndarray:
        return forward_kinematics(self._arm_vectors[1], self.y[4:6])

    def master_velocity(self) -> np.ndarray:
        return jacobian(self._arm_vectors[0], self.y[0:2]) @ self.y[2:4]

    def slave_velocity(self) -> np.ndarray:
        return jacobian(self._arm_vectors[1], self.y[4:6]) @ self.y[6:8]

    def signal_index(self, prefix: str) -> list[int]:
        """The two log columns of a vector signal (``xm``, ``FE``, ``tau_m``, ...)."""
        return [self.column[c] for c in _pair_columns(prefix)]

    def signal(self, row: np.ndarray, prefix: str) -> np.ndarray:
        """A vector signal (``xm``, ``FE``, ``tau_m``, ...) of a log row (a copy)."""
        first = self._signal_first.get(prefix)
        if first is None:  # once per signal: its columns are adjacent, x then y
            i, j = self.signal_index(prefix)
            if j != i + 1:
                return row[[i, j]]
            first = self._signal_first[prefix] = i
        return row[first : first + 2].copy()

    def observed_forces(self, row: np.ndarray | None = None):
        """(F_H, F_E) [N] as the controller knows them at a log row (the last by default)."""
        return self.controller.observed_forces(self.last_row if row is None else row, self.column)

    @property
    def reason(self) -> str:
        return STATUS_REASONS[self.status]

    # -- running ------------------------------------------------------------------------
    def new_log(self, count: int) -> np.ndarray:
        """An empty log for ``count`` ticks."""
        return np.empty((count, self.log_width))

    @staticmethod
    def _check_count(count) -> None:
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
            raise ValueError(f"count = {count!r}: expected a whole number of ticks >= 0")

    def _check_log(self, count, log) -> None:
        if (
            not isinstance(log, np.ndarray)
            or log.dtype != np.float64
            or log.ndim != 2
            or log.shape[0] < count
            or log.shape[1] != self.log_width
            or not log.flags.c_contiguous
            or not log.flags.writeable
        ):
            shape = getattr(log, "shape", None)
            raise ValueError(
                f"log of shape {shape}: expected a writable C-contiguous float64 array of "
                f"at least ({count}, {self.log_width}) for {count} ticks"
            )

    def advance(self, count: int, log: np.ndarray | None = None) -> int:
        """Run ``count`` ticks (fewer if the run stops) in the world; returns the ticks done.

        ``log``, if given, must be a float64 array of at least ``count`` rows and
        ``log_width`` columns; its first rows receive the signals.  After a stop,
        ``status`` and ``reason`` say why and further calls do nothing.
        """
        self._check_count(count)
        if log is None:
            log = self.new_log(count)
        self._check_log(count, log)
        return self.advance_into(count, log)

    def advance_into(self, count: int, log: np.ndarray) -> int:
        """:meth:`advance` without its checks, for a caller that made ``log`` with
        :meth:`new_log` for at least ``count`` ticks (an environment's step)."""
        if self.status != STATUS_OK or count == 0:
            return 0
        if self.world.static:
            self.force_law[:] = self.world.force_law()
            done = self._run(count, log)
        elif (compiled := self.world.compiled()) is not None:  # the ticks in one call
            done = self._run_scene(count, log, *compiled)
        else:
            done = 0
            while done < count:
                self.force_law[:] = self.world.force_law()
                if self._run(1, log[done : done + 1]) == 0:
                    break
                row = log[done]
                xs = self.column["xs_x"]  # xs_x, xs_y, xs_dot_x, xs_dot_y: adjacent columns
                self.world.react(row[xs : xs + 2], row[xs + 2 : xs + 4], self.dt)
                done += 1
        if done:
            self.last_row = log[done - 1].copy()
        return done

    def _finish_run(self, done: int, status: int) -> None:
        self.ticks += done
        self.t = self.ticks * self.dt
        self.status = int(status)

    def _loop_arguments(self, clock, count: int, log: np.ndarray) -> tuple:
        """The compiled loop's arguments (:func:`teleop_gym.model.loop._loop`); ``clock`` is
        its start time (the scene loop takes the tick count there)."""
        return (
            self.params,
            self.cstate,
            self._arm_vectors[0],
            self._arm_vectors[1],
            self.y,
            clock,
            self.dt,
            self.substeps,
            self.hand,
            self.force_law,
            self.force_scaling,
            self.singularity_margin,
            self.max_joint_speed,
            self.passivity,
            count,
            log,
            self._meas,
            self._out,
        )

    def _run(self, count: int, log: np.ndarray) -> int:
        done, status = self.loop(*self._loop_arguments(self.t, count, log))
        self._finish_run(int(done), int(status))
        return int(done)

    def _run_scene(self, count: int, log: np.ndarray, scene, addresses) -> int:
        """``count`` ticks in a pymunk scene from compiled code
        (:mod:`teleop_gym.world.chipmunk`): the same exchange as the Python tick."""
        from teleop_gym.world.chipmunk import scene_loop

        done, status = scene_loop(self.loop)(
            *self._loop_arguments(self.ticks, count, log),
            scene,
            addresses,
            self.world.history_rows(count),
        )
        self.world.ticked(int(done))
        self._finish_run(int(done), int(status))
        return int(done)

    def operator_view(self):
        """What the operator perceives now (from the last logged tick); over a channel
        the operator, at the master site, sees the slave late (:meth:`master_site_view`)."""
        from teleop_gym.operators import OperatorView

        row = self.last_row if self.channel is None else self.master_site_view(self.last_row)[0]
        return OperatorView(
            t=self.t,
            dt=self.operator_period,
            xm=self.signal(row, "xm"),
            xm_dot=self.signal(row, "xm_dot"),
            felt_force=self.signal(row, "FE"),
            task=self.task,
            xs=self.signal(row, "xs"),
            xs_dot=self.signal(row, "xs_dot"),
        )

    def run(self, duration: float, each_period=None) -> RunResult:
        """Run for ``duration`` seconds (or to a stop) with the hand source; the log.

        A static hand source (the paper's force, a harmonic or constant force) acts
        continuously and the loop runs in one call; any other is asked for its force
        every ``operator_period``. ``each_period()``, if given, is called after every
        operator period's ticks (the run then goes period by period whatever the hand
        source: the same ticks, split).
        """
        count = int(round(duration / self.dt))
        log = self.new_log(count)
        asks = self.operator is not None and not self.operator.static
        if not asks and each_period is None:
            done = self.advance(count, log)
        else:
            chunk = max(1, int(round(self.operator_period / self.dt)))
            done = 0
            while done < count and self.status == STATUS_OK:
                if asks:
                    self.set_hand(self.operator.hand_vector(self.operator_view()))
                n = min(chunk, count - done)
                done += self.advance(n, log[done : done + n])
                if each_period is not None:
                    each_period()
        return RunResult(log[:done].copy(), self.reason, self.t, self.columns)


class RunResult:
    """A logged run: ``log`` (ticks x columns), how and when it ended.

    :param log: one row a tick, in the order of ``columns``
    :param reason: why the run ended (``ok`` if it ran its length; docs/model.md)
    :param t_end: [s] the time it ended
    :param columns: the log's column names (``BASE_COLUMNS`` and a controller's own)
    """

    def __init__(self, log: np.ndarray, reason: str, t_end: float, columns=BASE_COLUMNS):
        self.log, self.reason, self.t_end = log, reason, t_end
        self.column_names = tuple(columns)
        self.column = {name: i for i, name in enumerate(self.column_names)}

    def __getitem__(self, name: str) -> np.ndarray:
        return self.log[:, self.column[name]]

    def columns(self, *names: str) -> np.ndarray:
        """(ticks, len(names)) of the named columns."""
        return self.log[:, [self.column[n] for n in names]]

    def pair(self, prefix: str) -> np.ndarray:
        """(ticks, 2) for a vector signal such as ``xm``, ``e11``, ``T1``, ``FH``."""
        return self.columns(*_pair_columns(prefix))

    @property
    def t(self) -> np.ndarray:
        return self.log[:, 0]


_SHARED = ("dt", "substeps", "force_scaling", "singularity_margin", "max_joint_speed")


def batchable(sims) -> bool:
    """Whether :func:`advance_batch` can step these simulations in one call: one
    controller, static worlds (the pymunk scenes react every tick), the same clocks,
    arms and limits."""
    first = sims[0]
    return all(
        s.world.static
        and s.loop is first.loop
        and s.log_width == first.log_width
        and s.params.shape == first.params.shape
        and s.cstate.shape == first.cstate.shape
        and all(getattr(s, k) == getattr(first, k) for k in _SHARED)
        and all(
            np.array_equal(a, b) for a, b in zip(s._arm_vectors, first._arm_vectors, strict=True)
        )
        for s in sims
    )


_STACKED = ("params", "cstate", "y", "hand", "force_law", "passivity", "_meas", "_out")


class Stacked:
    """Arrays of N objects in stacked arrays, each object's array bound to a view of
    its row (attribute names ``keys``), so that a compiled call over the N objects
    takes the stacks with no copy in or out. An object that rebinds an array (a
    ``reset`` does) is noticed by identity and copied into its row before the next call."""

    def __init__(self, keys):
        self.keys = tuple(keys)
        self.objects: list = []

    def bind(self, objects) -> dict:
        """The stacks for ``objects`` (rebuilt if the objects or a shape changed)."""
        if len(objects) != len(self.objects) or not all(map(is_, objects, self.objects)):
            self._build(objects)
        views = self.views
        if all(  # every array still its view (the common call: the checks in C's loops)
            all(map(is_, map(getattr, objects, repeat(key)), views[key])) for key in self.keys
        ):
            return self.stack
        for j, item in enumerate(objects):
            for key in self.keys:
                array, view = getattr(item, key), views[key][j]
                if array is not view:
                    if array.shape != view.shape:
                        self._build(objects)
                        return self.bind(objects)
                    view[:] = array
                    setattr(item, key, view)
        return self.stack

    # a pickle or a deep copy keeps each object's array but not its being a view of the
    # stack (numpy copies a view on its own): the copy starts with no stacks and builds
    # them from its objects' arrays on its first call
    def __getstate__(self):
        return {"keys": self.keys, "objects": []}

    def __setstate__(self, state):
        self.__dict__.update(state)

    def _build(self, objects) -> None:
        self.objects = list(objects)
        self.stack = {key: np.stack([getattr(s, key) for s in objects]) for key in self.keys}
        self.views = {key: list(self.stack[key]) for key in self.keys}


class BatchState(Stacked):
    """The loop state of N simulations, stacked (:class:`Stacked`) for
    :func:`advance_batch`."""

    def __init__(self):
        super().__init__(_STACKED)


def _batch_loop(loop):
    from teleop_gym.model.loop import derived_loop, make_batch_loop

    return derived_loop(loop, "_batch", make_batch_loop)


def advance_batch(
    sims, count: int, logs, state: BatchState | None = None, active=None
) -> list[int]:
    """``sims[i].advance(count, logs[i])`` for every i, in one compiled call whose
    simulations run on every core (:func:`batchable` ones; the result is the same as
    advancing them one by one, bit for bit). Returns the ticks each one did.

    ``state`` (a :class:`BatchState` kept by the caller across calls, as the vector
    environment does) holds the simulations' arrays stacked; without it they are
    stacked for this call only, and ``count`` and the logs are checked (a caller with
    a state hands in logs made by :meth:`Simulation.new_log` for ``count`` ticks).
    ``active`` (a flag per simulation) leaves the others as they are (0 ticks), so
    that the stacks stay those of the same simulations."""
    if state is None:  # a caller's own stacks come with logs it made (the vector env)
        for sim, log in zip(sims, logs, strict=True):
            sim._check_count(count)
            sim._check_log(count, log)
        state = BatchState()
    first = sims[0]
    stack = state.bind(sims)
    if active is None:
        active = [True] * len(sims)
    counts = np.array(
        [count if on and s.status == STATUS_OK else 0 for s, on in zip(sims, active, strict=True)],
        dtype=np.int64,
    )  # a stopped simulation does nothing
    for sim, n in zip(sims, counts, strict=True):
        if n:
            sim.force_law[:] = sim.world.force_law()
    rows = state.rows = (
        state.rows
        if getattr(state, "rows", None) is not None
        and state.rows.shape == (len(sims), count, first.log_width)
        else np.empty((len(sims), count, first.log_width))
    )
    ticks = np.zeros(len(sims), np.int64)
    status = np.zeros(len(sims), np.int64)
    _batch_loop(first.loop)(
        stack["params"],
        stack["cstate"],
        first._arm_vectors[0],
        first._arm_vectors[1],
        stack["y"],
        np.array([s.t for s in sims], dtype=np.float64),
        first.dt,
        first.substeps,
        stack["hand"],
        stack["force_law"],
        first.force_scaling,
        first.singularity_margin,
        first.max_joint_speed,
        stack["passivity"],
        counts,
        rows,
        stack["_meas"],
        stack["_out"],
        ticks,
        status,
    )
    done = [0] * len(sims)
    for i, sim in enumerate(sims):
        if not counts[i]:
            continue
        n = int(ticks[i])
        logs[i][:n] = rows[i, :n]
        sim._finish_run(n, int(status[i]))
        if n:
            sim.last_row = logs[i][n - 1].copy()
        done[i] = n
    return done
