"""MIF: coordination control with measurable forces, no model [TMDB] section 3 (docs/model.md 4).

Measurement: task-space positions and velocities of both arms and the forces
F_H, F_E (nothing else reaches the kernel).

    x    = (xm, xm - xs),  x_d = (xi_d, 0),  e1 = x_d - x        (4), (5)
    e2   = e1' + alpha2 e1                                         (24)
    ubar = (ks + 1)[e2(t) - e2(t0) + alpha1 Int e2] + (beta1 + beta2) Int sgn(e2)   (34)
    Tbar = ubar - Fbar,   Fbar = (F_H + F_E, -F_E)                 (26), (13)
    T1 = Tbar_top + Tbar_bottom,  T2 = -Tbar_bottom                (9)-(13)

The target system (20)-(23) is driven by the measured F_H + F_E.
"""

from __future__ import annotations

from teleop_gym.controllers.layout import (
    P_ALPHA1,
    P_ALPHA2,
    P_BETA,
    P_DAMPING,
    P_FIELD,
    P_GAMMA,
    P_KS,
    P_MASS,
    P_PROPAGATOR,
    P_STIFFNESS,
    P_SUBSTEP,
    P_TARGET_FORCE,
    S_TARGET,
)
from teleop_gym.controllers.rise import (
    coordination_errors_into,
    rise_term_into,
    write_coordination_output,
)
from teleop_gym.core.jit import kernel
from teleop_gym.model.loop import control_work, joint_torques_from_task_forces, make_loop, measured
from teleop_gym.model.target import (
    PROPAGATOR_SIZE,
    TARGET_WORK_SIZE,
    advance_target_into,
    target_derivative_into,
)
from teleop_gym.model.velocity_field import FIELD_SIZE


@kernel(inline=True)
def mif_control(
    params, state, xm, xm_dot, xs, xs_dot, hand_force, environment_force, dt, out, work
):
    """One MIF tick: writes T1, T2 (held over the tick) and advances the target; its
    vectors live in ``work`` (:func:`teleop_gym.model.loop.control_work`): nothing allocated."""
    field = params[P_FIELD : P_FIELD + FIELD_SIZE]
    gamma, mass = params[P_GAMMA], params[P_MASS]
    damping, stiffness = params[P_DAMPING], params[P_STIFFNESS]
    target = state[S_TARGET : S_TARGET + 6]
    accel, derivative, e1, e1_dot = work[0:2], work[2:8], work[8:12], work[12:16]
    e2, tbar, stages = work[16:20], work[20:24], work[24 : 24 + TARGET_WORK_SIZE]
    for i in range(2):  # (F_H + F_E + the assistant's force) / M_T, (21)
        accel[i] = (hand_force[i] + environment_force[i] + params[P_TARGET_FORCE + i]) / mass
    target_derivative_into(target, 2, accel, gamma, mass, damping, stiffness, field, derivative)
    xi_dot = derivative[0:2]
    coordination_errors_into(target, xi_dot, xm, xm_dot, xs, xs_dot, e1, e1_dot)
    for i in range(4):
        e2[i] = e1_dot[i] + params[P_ALPHA2] * e1[i]
    gain = params[P_KS] + 1.0
    rise_term_into(state, e2, gain, params[P_ALPHA1], params[P_BETA], dt, tbar)  # ubar
    for i in range(2):  # Tbar = ubar - Fbar, (26)
        tbar[i] -= hand_force[i] + environment_force[i]
        tbar[2 + i] += environment_force[i]
    write_coordination_output(out, tbar, target, xi_dot, e1)
    advance_target_into(
        target,
        2,
        accel,
        gamma,
        mass,
        damping,
        stiffness,
        field,
        dt,
        params[P_SUBSTEP],
        stages,
        params[P_PROPAGATOR : P_PROPAGATOR + PROPAGATOR_SIZE],
    )


@kernel(inline=True)
def mif_tick(params, state, arm_master, arm_slave, y, meas, dt, out):
    """The loop's tick (teleop_gym.model.loop): MIF measures positions, velocities and forces."""
    xm, xm_dot, xs, xs_dot, jm, js, fh, fe = measured(meas)
    mif_control(params, state, xm, xm_dot, xs, xs_dot, fh, fe, dt, out, control_work(meas))
    joint_torques_from_task_forces(out, jm, js)


mif_loop = make_loop(mif_tick, "mif_loop")  # the loop with this tick


# -- the Python side -------------------------------------------------------------------
from teleop_gym.controllers.base import (  # noqa: E402
    Condition,
    Controller,
    positive_gains,
    register,
)


@register
class MIFController(Controller):
    """MIF (34) with the target (20)-(23). Gains: ks, beta = beta1 + beta2, alpha1, alpha2."""

    name = "mif"
    loop = staticmethod(mif_loop)
    max_stable_tick = 5e-3  # [s] measured: at 10 ms the loop ran away
    default_target_damping = 10.0  # [N s/m] against a pymunk coupling (docs/worlds.md)
    measures = ("xm", "xm_dot", "xs", "xs_dot", "F_H", "F_E")
    channel_exchange = "motion-force"  # docs/model.md 10: over a channel, waves or TDPA
    default_gains = {"ks": 100.0, "beta": 100.0, "alpha1": 2.0, "alpha2": 2.0}

    def validate(self) -> None:
        positive_gains(self, self.default_gains)

    def fill_parameters(self, params):
        params[P_KS] = self.gains["ks"]
        params[P_BETA] = self.gains["beta"]
        params[P_ALPHA1] = self.gains["alpha1"]
        params[P_ALPHA2] = self.gains["alpha2"]

    def sampled_limits(self, dt_control, arms=(), joints=None):
        """ubar feeds the velocity error back with (ks + 1) on the coupled plant, whose
        inertia in x = (xm, xm - xs) is M_x = [[L_m + L_s, -L_s], [-L_s, L_s]] (L: an
        arm's task-space inertia): held over a tick, the velocity loop is
        v+ = (1 - (ks + 1) dt / mu) v, stable for (ks + 1) dt < 2 mu_min(M_x); the
        first-order e1 loop (alpha2) and the integral (alpha1) need alpha dt < 2."""
        from teleop_gym.controllers.conditions import coupled_inertia_min

        found = []
        if arms and joints is not None:
            mu = coupled_inertia_min(arms, joints)
            found.append(
                (
                    "gains.mif.ks",
                    self.gains["ks"],
                    2.0 * mu / dt_control - 1.0,
                    f"(ks + 1) dt_control < 2 mu_min: the velocity loop held over a tick, "
                    f"mu_min = {mu:.4g} kg the coupled arms' smallest task-space inertia "
                    "at the start",
                )
            )
        for key in ("alpha1", "alpha2"):
            found.append(
                (
                    f"gains.mif.{key}",
                    self.gains[key],
                    2.0 / dt_control,
                    f"{key} dt_control < 2: its first-order loop held over a tick",
                )
            )
        return found

    def conditions(self, arms=()):
        found = []
        for key in ("alpha1", "alpha2"):
            value = self.gains[key]
            found.append(
                Condition(
                    f"{key} > 2",
                    value > 2.0,
                    f"{key} = {value:g}",
                    "[TMDB] Theorem 1 (the paper's own run uses 2)",
                )
            )
        return found

    @classmethod
    def run_metrics(cls, result) -> dict:
        from teleop_gym.model.analysis import force_ripple

        return {"force_ripple": force_ripple(result)}
