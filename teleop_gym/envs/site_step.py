"""The master site's part of a compiled step (envs/remote.py, the delay ids).

Over a channel the agent works at the master site: the slave's position, velocity and
F_E it knows are those of the packet it holds, sent ``delay`` ago
(:meth:`Simulation.master_site_view`), and the lead over the pace is taken as of that
packet (:meth:`MasterSite._observation_from`). These kernels do the same inside the
operator's and the assistant's compiled steps (:mod:`teleop_gym.envs.operator_step`,
:mod:`teleop_gym.envs.assist_step`), with the same arithmetic, so a delay id's episode
has the same bits either way (tests/test_compiled_step.py).

:class:`MasterSiteArrays` holds what a step passes them: ``site_columns`` (whether the
step is at the master site, where the held packet and the tick it was sent at sit in
the loop's state, the log columns the packet's entries replace), ``site_values`` (the
contour task's pace, the observation's delay entry), the slave's progress store
(MasterSite's arrays) and two work arrays. Without a channel the arrays are empty and
the kernels are not called.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.core.jit import kernel
from teleop_gym.envs.task import K_NOMINAL, RESULT_SIZE, observe_into

# site_columns: whether the step is at the master site, the held packet's first entry
# and its sent tick in the loop's state, the 6 log columns it replaces, its 6 entries
S_REMOTE, S_HELD, S_LATEST, S_COLUMNS, S_ENTRIES = 0, 1, 2, 3, 9
SITE_COLUMNS_SIZE = 15
V_PACE, V_DELAY_ENTRY = 0, 1  # site_values
SITE_VALUES_SIZE = 2
# the steps of TeleopEnv that a compiled step stands for (a class that overrides one of
# them steps in Python), and the two of them the master site has its own of
STEP_METHODS = (
    "step",
    "_check_action",
    "_begin_step",
    "_end_step",
    "_end_step_after_task",
    "_finish_step",
    "_observation_from",
)
SITE_METHODS = ("_end_step_after_task", "_observation_from")


def own_step(env, base) -> bool:
    """Whether ``env``'s step is ``base``'s own (TeleopEnv's), at the master site with
    MasterSite's two methods (a class that declares ``master_site``, envs/remote.py),
    and its channel there exactly where it is at the master site."""
    site = getattr(type(env), "master_site", None)
    for name in STEP_METHODS:
        methods = site if site is not None and name in SITE_METHODS else base
        if getattr(type(env), name) is not getattr(methods, name):
            return False
    return (env.sim.channel is None) == (site is None)


@kernel(inline=True)
def master_site_view(row, loop_state, site_columns, view):
    """``row`` as the master site knows it (Simulation.master_site_view, after a tick):
    the slave's position, velocity and F_E from the held packet, into ``view``."""
    for j in range(row.shape[0]):
        view[j] = row[j]
    held = site_columns[S_HELD]
    for j in range(6):
        view[site_columns[S_COLUMNS + j]] = loop_state[held + site_columns[S_ENTRIES + j]]


@kernel(inline=True)
def keep_progress(ticks, state, nominal_ticks, nominal_values, nominal_count):
    """MasterSite.keep_progress after ``ticks`` ticks: the slave's progress by the tick
    of the step's last row."""
    count = nominal_count[0]
    nominal_ticks[count] = ticks - 1
    nominal_values[count] = state[K_NOMINAL]
    nominal_count[0] = count + 1


@kernel(inline=True)
def master_site_observation(
    last,
    ticks,
    t,
    loop_state,
    dt,
    contour,
    columns,
    constants,
    state,
    site_columns,
    site_values,
    nominal_ticks,
    nominal_values,
    count,
    view,
    site_result,
):
    """The task's entries as the master site knows them after ``ticks`` ticks
    (MasterSite._observation_from) into ``site_result``: at the view of the last row,
    with the lead as of the held packet (the progress then, and the pace since)."""
    sent = -1  # before the first tick: the start, which both sites know
    seen = last
    if ticks > 0:
        master_site_view(last, loop_state, site_columns, view)
        seen = view
        sent = np.int64(loop_state[site_columns[S_LATEST]])
    nominal = state[K_NOMINAL]
    if count > 0:
        k = count  # bisect_right over the sorted ticks: the entries at or before it
        while k > 0 and nominal_ticks[k - 1] > sent:
            k -= 1
        k = max(0, k - 1)
        late = ticks - 1 - sent  # ticks since the packet
        state[K_NOMINAL] = nominal_values[k] + site_values[V_PACE] * late * dt
    for j in range(site_result.shape[0]):
        site_result[j] = 0.0
    observe_into(seen, contour, columns, constants, state, t, site_result)
    state[K_NOMINAL] = nominal


class MasterSiteArrays:
    """A compiled step's master-site arrays for ``env`` (see the module docstring)."""

    def __init__(self, env):
        sim = env.sim
        self.remote = sim.channel is not None
        site = np.zeros(SITE_COLUMNS_SIZE, dtype=np.int64)
        self.values = np.zeros(SITE_VALUES_SIZE)
        if self.remote:
            held, latest = sim.channel.held_offsets(sim.dt, "back")
            held_columns, held_entries = sim._held_map
            site[S_REMOTE], site[S_HELD], site[S_LATEST] = 1, held, latest
            site[S_COLUMNS : S_COLUMNS + 6] = held_columns
            site[S_ENTRIES : S_ENTRIES + 6] = held_entries
            self.values[V_PACE] = float(env.task.pace)
        self.columns = site
        self.view = np.empty(sim.log_width)
        self.result = np.zeros(RESULT_SIZE)
        # no store of the slave's progress without a site (the call's arguments' types)
        self.no_progress = (np.zeros(1, np.int64), np.zeros(1), np.zeros(1, np.int64))

    def progress(self, env) -> tuple:
        """The slave's progress store a step appends to (MasterSite's); the empty one
        without a site."""
        if not self.remote:
            return self.no_progress
        return env._nominal_ticks, env._nominals, env._nominal_count

    def arguments(self, env) -> tuple:
        """A step's site arguments: the columns, the values (the delay entry set), the
        progress store and the two work arrays."""
        if self.remote:
            self.values[V_DELAY_ENTRY] = env.delay_entry()
        return (self.columns, self.values, *self.progress(env), self.view, self.result)
