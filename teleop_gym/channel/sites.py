"""The two sites and the channel between them, as one tick that wraps any controller's.

The loop of :mod:`teleop_gym.model.loop` hands a tick the whole plant's measurement,
as if master and slave shared one computer. Over a network they do not: the master
site measures the master arm and the hand force F_H, the slave site the slave arm
and the environment's force F_E, and each learns the other's only from packets
that arrive late, or not at all (docs/model.md section 10).

:func:`channel_loop` binds a controller's own tick twice into one tick of the loop:

1. each site sends a packet of what it measures now (every ``period`` ticks); the
   channel gives each packet a delay (a constant number of ticks plus a uniform
   jitter) or loses it (Bernoulli, or a Gilbert-Elliott burst);
2. each site takes the newest packet that has arrived (older ones arriving late are
   dropped) and holds the last one it has;
3. the master site runs the controller's tick on its own copy of the controller's
   state with a measurement in which the slave's quantities are the held packet's
   (``view``), and keeps the master arm's torque; the slave site does the same the
   other way round and keeps the slave arm's torque;
4. ``passivity``: wave variables (the slave's motion command and the force reflected
   to the master travel as waves) or the time-domain passivity approach (an
   observer of each port's energy and a variable damper at each port that never
   lets a port put out more energy than the other port has taken in).

With no delay, no loss and no passivity tool the two copies receive what the
shared computer had and compute the same numbers: the run equals the one-computer
loop bit for bit (a test).

Layouts: the controller's parameters, then :data:`CHANNEL_PARAMETERS`; the state
is the master site's controller state, the slave site's, then the channel's
(:data:`CS_HEADER` entries and one block per direction).
"""

from __future__ import annotations

import math

from teleop_gym.channel.indices import (
    B_BAD,
    B_HELD,
    B_LATEST,
    B_LOST,
    B_RNG,
    B_SENT,
    B_SLOTS,
    CP_BAD_LOSS,
    CP_CAPACITY,
    CP_COUPLING,
    CP_DELAY,
    CP_ENTER,
    CP_EXCHANGE,
    CP_EXIT,
    CP_FE_ESTIMATED,
    CP_JITTER,
    CP_LOSS,
    CP_MODE,
    CP_PERIOD,
    CP_WAVE_B,
    CP_WAVE_FILTER,
    CS_C_DISSIPATED,
    CS_C_IN_M,
    CS_C_IN_S,
    CS_C_OUT_M,
    CS_C_OUT_S,
    CS_DISSIPATED_M,
    CS_DISSIPATED_S,
    CS_E_IN_M,
    CS_E_IN_S,
    CS_E_OUT_M,
    CS_E_OUT_S,
    CS_FILTERED_M,
    CS_FILTERED_S,
    CS_HEADER,
    CS_OFFSET,
    CS_OUT_M,
    CS_SAVED,
    CS_TICK,
    CS_WAVE_ENERGY,
    CS_WAVE_M,
    CS_WAVE_S,
    CS_XSD,
    CS_YIELD,
    K_ENERGY,
    K_F,
    K_F_ARM,
    K_J,
    K_Q,
    K_QD,
    K_WAVE,
    K_X,
    K_XD,
    LCG_A,
    LCG_C,
    LCG_M,
    MODE_NONE,
    MODE_TDPA,
    MODE_WAVE,
    PACKET_SIZE,
    YIELD_TAU,
    block_size,
)
from teleop_gym.controllers.layout import PARAMETER_SIZE, S_FE_REMOTE, STATE_SIZE
from teleop_gym.core.jit import kernel
from teleop_gym.model.loop import (
    M_F_MASTER,
    M_F_SLAVE,
    M_FE,
    M_FH,
    M_JM,
    M_JS,
    M_XM,
    M_XM_DOT,
    M_XS,
    M_XS_DOT,
    O_E12,
    O_STATUS,
    O_T1,
    O_T2,
    O_TAU_MASTER,
    O_TAU_SLAVE,
    OUTPUT_SIZE,
    bind,
    derived_loop,
    make_loop,
)

SAVED_MEAS = 24  # the measurement's own entries (the rest of meas is work space)


@kernel(inline=True)
def uniform(block):
    """The next draw in [0, 1) of the block's generator: x <- (a x + c) mod 2^52 (the
    multiplier of drand48; integer arithmetic that wraps in compiled code and is exact
    in Python, so both give the same stream)."""
    x = int(block[B_RNG])
    x = (LCG_A * x + LCG_C) % LCG_M
    block[B_RNG] = float(x)
    return x / LCG_M


@kernel(inline=True)
def site_offsets(side):
    """Where a site's quantities sit (``side`` 0: the master, 1: the slave): its joints in
    ``y``, and x, x', J, its force (F_H or F_E) and its arm's force in the measurement."""
    if side == 0:
        return 0, M_XM, M_XM_DOT, M_JM, M_FH, M_F_MASTER
    return 4, M_XS, M_XS_DOT, M_JS, M_FE, M_F_SLAVE


@kernel(inline=True)
def write_packet(packet, saved, side, force0, force1, wave0, wave1, energy):
    """What a site measures now (``side`` 0: the master, 1: the slave), the force it sends
    (F_H, or F_E measured or estimated), its last wave and the energy its port has taken in."""
    q, xo, vo, jo, fo, ao = site_offsets(side)
    packet[K_F], packet[K_F + 1] = force0, force1
    for i in range(2):
        packet[K_Q + i] = saved[SAVED_MEAS + q + i]
        packet[K_QD + i] = saved[SAVED_MEAS + q + 2 + i]
        packet[K_X + i] = saved[xo + i]
        packet[K_XD + i] = saved[vo + i]
        packet[K_F_ARM + i] = saved[ao + i]
    for i in range(4):
        packet[K_J + i] = saved[jo + i]
    packet[K_WAVE] = wave0
    packet[K_WAVE + 1] = wave1
    packet[K_ENERGY] = energy


@kernel(inline=True)
def send(block, cp, n, saved, side, force0, force1, wave0, wave1, energy):
    """The packet sent at tick ``n``: lost, or due at ``n + delay + jitter``."""
    capacity = int(cp[CP_CAPACITY])
    if cp[CP_ENTER] > 0.0:  # Gilbert-Elliott: the state moves before the packet
        u = uniform(block)
        if block[B_BAD] == 0.0:
            if u < cp[CP_ENTER]:
                block[B_BAD] = 1.0
        elif u < cp[CP_EXIT]:
            block[B_BAD] = 0.0
    loss = cp[CP_BAD_LOSS] if block[B_BAD] != 0.0 else cp[CP_LOSS]
    block[B_SENT] += 1.0
    if loss > 0.0 and uniform(block) < loss:
        block[B_LOST] += 1.0
        return
    due = n + int(cp[CP_DELAY])
    jitter = int(cp[CP_JITTER])
    if jitter > 0:
        due += min(int(uniform(block) * (jitter + 1)), jitter)
    slot = B_SLOTS + 2 * (due % capacity)
    block[slot], block[slot + 1] = float(due), float(n)  # the newest due then wins
    start = B_SLOTS + 2 * capacity + PACKET_SIZE * (n % capacity)
    write_packet(
        block[start : start + PACKET_SIZE], saved, side, force0, force1, wave0, wave1, energy
    )


@kernel(inline=True)
def receive(block, cp, n):
    """The packet due at tick ``n`` into the held packet, if it is newer than the held
    one (a packet overtaken by a later one is dropped); else the held one stays."""
    capacity = int(cp[CP_CAPACITY])
    slot = B_SLOTS + 2 * (n % capacity)
    if block[slot] != float(n) or block[slot + 1] <= block[B_LATEST]:
        return
    sent = int(block[slot + 1])
    block[B_LATEST] = float(sent)
    start = B_SLOTS + 2 * capacity + PACKET_SIZE * (sent % capacity)
    for i in range(PACKET_SIZE):
        block[B_HELD + i] = block[start + i]


@kernel(inline=True)
def view_remote(meas, y, packet, side):
    """The other site's quantities in the measurement and the joint state from a packet
    (``side``: the site whose quantities are replaced)."""
    q, xo, vo, jo, fo, ao = site_offsets(side)
    for i in range(2):
        y[q + i] = packet[K_Q + i]
        y[q + 2 + i] = packet[K_QD + i]
        meas[xo + i] = packet[K_X + i]
        meas[vo + i] = packet[K_XD + i]
        meas[fo + i] = packet[K_F + i]
        meas[ao + i] = packet[K_F_ARM + i]
    for i in range(4):
        meas[jo + i] = packet[K_J + i]


@kernel(inline=True)
def view_motion(meas, side, x0, x1, v0, v1):
    """The site ``side``'s motion in the measurement set to (x, v)."""
    xo = M_XM if side == 0 else M_XS
    vo = M_XM_DOT if side == 0 else M_XS_DOT
    meas[xo], meas[xo + 1], meas[vo], meas[vo + 1] = x0, x1, v0, v1


@kernel(inline=True)
def channel_port(ch, at_in, at_out, power, scale2, budget, dt):
    """One port of the channel's own two-port (TDPA on the motion forward, the force
    back): ``power`` flows into the channel. The observer adds it to the port's input
    or output energy; with ``scale2 > 0`` (|x'|^2 at the master, |F_E|^2 at the slave)
    the controller lets the port put out at most ``budget`` (the other port's input
    energy as last received) and returns the damper's coefficient that cuts this
    tick's output to what is left (0: none needed); the dissipated energy is added."""
    if power >= 0.0:
        ch[at_in] += power * dt
        return 0.0
    excess = ch[at_out] - power * dt - budget
    if scale2 == 0.0 or excess <= 0.0:
        ch[at_out] -= power * dt
        return 0.0
    ch[at_out] = max(ch[at_out], budget)
    ch[CS_C_DISSIPATED] += excess
    return excess / (dt * scale2)


@kernel(inline=True)
def restore(meas, y, saved):
    for i in range(SAVED_MEAS):
        meas[i] = saved[i]
    for i in range(8):
        y[i] = saved[SAVED_MEAS + i]


@kernel(inline=True)
def passivity_port(out, tau, y, q, dt, budget, energy_in, energy_out, mode):
    """One port of the time-domain passivity approach, in joint space: the power the
    arm puts into the network is ``-tau . q'`` (``q`` the arm's offset in ``y``). The
    observer adds it to the port's input or output energy; with ``mode`` TDPA the
    controller damps the output so that the port's output energy never exceeds
    ``budget`` (the other port's input energy as last received). Returns the energy
    dissipated this tick."""
    power = -(out[tau] * y[q + 2] + out[tau + 1] * y[q + 3])
    if power >= 0.0:
        energy_in[0] += power * dt
        return 0.0
    speed2 = y[q + 2] * y[q + 2] + y[q + 3] * y[q + 3]
    excess = energy_out[0] - power * dt - budget
    if mode != MODE_TDPA or excess <= 0.0 or speed2 == 0.0:
        energy_out[0] -= power * dt
        return 0.0
    alpha = excess / (dt * speed2)  # the damper's coefficient [N m s]
    out[tau] -= alpha * y[q + 2]
    out[tau + 1] -= alpha * y[q + 3]
    energy_out[0] = max(energy_out[0], budget)  # what the port could put out
    return excess


def _channel_tick(params, state, arm_master, arm_slave, y, meas, dt, out):
    """One tick of both sites (the module docstring); the controller's ``tick`` bound."""
    cp = params[PARAMETER_SIZE:]
    master = state[0:STATE_SIZE]
    slave = state[STATE_SIZE : 2 * STATE_SIZE]
    ch = state[2 * STATE_SIZE :]
    size = block_size(int(cp[CP_CAPACITY]))  # a direction's block
    forward = ch[CS_HEADER : CS_HEADER + size]  # master -> slave
    back = ch[CS_HEADER + size : CS_HEADER + 2 * size]  # slave -> master
    saved = ch[CS_SAVED : CS_SAVED + SAVED_MEAS + 8]
    for i in range(SAVED_MEAS):
        saved[i] = meas[i]
    for i in range(8):
        saved[SAVED_MEAS + i] = y[i]
    n = int(ch[CS_TICK])
    mode = cp[CP_MODE]
    b = cp[CP_WAVE_B]
    # the two-port whose energy the packets carry: the channel's own where the motion
    # goes forward and the force back, else the network's (docs/model.md 10)
    own = cp[CP_EXCHANGE] != 0.0
    fh0, fh1 = saved[M_FH], saved[M_FH + 1]
    fe0, fe1 = saved[M_FE], saved[M_FE + 1]  # the slave's own F_E
    estimated = cp[CP_FE_ESTIMATED] != 0.0
    if estimated:  # no force sensor: the slave controller's last estimate (docs/model.md 5b)
        fe0, fe1 = slave[S_FE_REMOTE], slave[S_FE_REMOTE + 1]
    if n == 0:  # the sites know each other's start (a handshake before the run)
        write_packet(forward[B_HELD : B_HELD + PACKET_SIZE], saved, 0, fh0, fh1, 0.0, 0.0, 0.0)
        write_packet(back[B_HELD : B_HELD + PACKET_SIZE], saved, 1, fe0, fe1, 0.0, 0.0, 0.0)
        ch[CS_XSD], ch[CS_XSD + 1] = saved[M_XM], saved[M_XM + 1]
    if n % int(cp[CP_PERIOD]) == 0:
        em = ch[CS_C_IN_M] if own else ch[CS_E_IN_M]
        es = ch[CS_C_IN_S] if own else ch[CS_E_IN_S]
        send(forward, cp, n, saved, 0, fh0, fh1, ch[CS_WAVE_M], ch[CS_WAVE_M + 1], em)
        send(back, cp, n, saved, 1, fe0, fe1, ch[CS_WAVE_S], ch[CS_WAVE_S + 1], es)
    receive(forward, cp, n)
    receive(back, cp, n)
    from_master = forward[B_HELD : B_HELD + PACKET_SIZE]
    from_slave = back[B_HELD : B_HELD + PACKET_SIZE]
    root = math.sqrt(2.0 * b) if mode == MODE_WAVE else 0.0
    if mode == MODE_WAVE:  # the received waves through a first-order low-pass (|H| <= 1)
        a = cp[CP_WAVE_FILTER]
        for i in range(2):
            ch[CS_FILTERED_M + i] += a * (from_slave[K_WAVE + i] - ch[CS_FILTERED_M + i])
            ch[CS_FILTERED_S + i] += a * (from_master[K_WAVE + i] - ch[CS_FILTERED_S + i])
    vm0, vm1 = ch[CS_FILTERED_M], ch[CS_FILTERED_M + 1]  # v_m at the master
    us0, us1 = ch[CS_FILTERED_S], ch[CS_FILTERED_S + 1]  # u_s at the slave
    xm0, xm1 = saved[M_XM], saved[M_XM + 1]
    vx0, vx1 = saved[M_XM_DOT], saved[M_XM_DOT + 1]  # the master's own velocity
    # -- the master site -------------------------------------------------------------
    view_remote(meas, y, from_slave, 1)
    fm0 = fm1 = 0.0
    if mode == MODE_WAVE:  # the force of the wave port, F_m = b xm' - sqrt(2b) v_m
        fm0 = b * vx0 - root * vm0
        fm1 = b * vx1 - root * vm1
        view_motion(meas, 1, xm0, xm1, vx0, vx1)  # no slave motion crosses but the waves
        meas[M_FE], meas[M_FE + 1] = -fm0, -fm1  # the environment as the master feels it
    elif own and mode == MODE_TDPA:  # the channel's port at the master: F_E arrives
        view_motion(meas, 1, xm0, xm1, vx0, vx1)  # no slave motion crosses but F_E
        f0, f1 = from_slave[K_F], from_slave[K_F + 1]
        k = cp[CP_COUPLING]
        if k != 0.0:  # a spring to the slave as received bounds the drift (docs/delay.md)
            f0 += k * (from_slave[K_X] - xm0)
            f1 += k * (from_slave[K_X + 1] - xm1)
        power = -(f0 * vx0 + f1 * vx1)  # into the channel
        alpha = channel_port(ch, CS_C_IN_M, CS_C_OUT_M, power, vx0 * vx0 + vx1 * vx1,
                             from_slave[K_ENERGY], dt)  # fmt: skip
        meas[M_FE], meas[M_FE + 1] = f0 - alpha * vx0, f1 - alpha * vx1  # a damper
    if estimated:  # the master's controller takes F_E as received into its state
        master[S_FE_REMOTE], master[S_FE_REMOTE + 1] = meas[M_FE], meas[M_FE + 1]
    tick(params, master, arm_master, arm_slave, y, meas, dt, out)  # noqa: F821 (bound)
    saved_out = ch[CS_OUT_M : CS_OUT_M + OUTPUT_SIZE]
    for i in range(OUTPUT_SIZE):
        saved_out[i] = out[i]
        out[i] = 0.0
    restore(meas, y, saved)
    # -- the slave site --------------------------------------------------------------
    view_remote(meas, y, from_master, 0)
    fs0 = fs1 = vd0 = vd1 = 0.0
    if mode == MODE_WAVE:  # the slave's port: its force F_s = -F_E, its command x_sd'
        fs0, fs1 = -fe0, -fe1
        vd0 = (root * us0 - fs0) / b
        vd1 = (root * us1 - fs1) / b
        view_motion(meas, 0, ch[CS_XSD], ch[CS_XSD + 1], vd0, vd1)
    elif own and mode == MODE_TDPA:  # the channel's port at the slave: the motion arrives
        c0, c1 = from_master[K_XD], from_master[K_XD + 1]
        power = fe0 * c0 + fe1 * c1  # into the channel
        beta = channel_port(ch, CS_C_IN_S, CS_C_OUT_S, power, fe0 * fe0 + fe1 * fe1,
                            from_master[K_ENERGY], dt)  # fmt: skip
        ch[CS_OFFSET] += beta * fe0 * dt  # the command yields along F_E, and stays moved
        ch[CS_OFFSET + 1] += beta * fe1 * dt
        y0, y1 = beta * fe0, beta * fe1  # the yield's velocity (its offset is exact)
        if estimated:  # low-passed: an estimated F_E answers it within a tick (CS_YIELD)
            g = dt / (YIELD_TAU + dt)
            ch[CS_YIELD] += g * (y0 - ch[CS_YIELD])
            ch[CS_YIELD + 1] += g * (y1 - ch[CS_YIELD + 1])
            y0, y1 = ch[CS_YIELD], ch[CS_YIELD + 1]
        view_motion(meas, 0, from_master[K_X] + ch[CS_OFFSET],
                    from_master[K_X + 1] + ch[CS_OFFSET + 1],
                    c0 + y0, c1 + y1)  # fmt: skip
    elif own:  # the channel's own energy observed (no controller)
        c0, c1 = from_master[K_XD], from_master[K_XD + 1]
        channel_port(ch, CS_C_IN_S, CS_C_OUT_S, fe0 * c0 + fe1 * c1, 0.0, 0.0, dt)
        f0, f1 = from_slave[K_F], from_slave[K_F + 1]
        channel_port(ch, CS_C_IN_M, CS_C_OUT_M, -(f0 * vx0 + f1 * vx1), 0.0, 0.0, dt)
    tick(params, slave, arm_master, arm_slave, y, meas, dt, out)  # noqa: F821 (bound)
    restore(meas, y, saved)
    # -- what reaches the arms: each site's own arm's torque ---------------------------
    if saved_out[O_STATUS] != 0.0:
        out[O_STATUS] = saved_out[O_STATUS]
        return
    if out[O_STATUS] != 0.0:
        return
    slave_torque = (out[O_TAU_SLAVE], out[O_TAU_SLAVE + 1], out[O_T2], out[O_T2 + 1])
    for i in range(OUTPUT_SIZE):
        out[i] = saved_out[i]
    out[O_TAU_SLAVE], out[O_TAU_SLAVE + 1] = slave_torque[0], slave_torque[1]
    out[O_T2], out[O_T2 + 1] = slave_torque[2], slave_torque[3]
    for i in range(2):  # the coordination error of the arms themselves
        out[O_E12 + i] = saved[M_XS + i] - saved[M_XM + i]
    if mode == MODE_WAVE:  # the waves each site sends next, the channel's energy
        ch[CS_WAVE_M] = root * vx0 - vm0
        ch[CS_WAVE_M + 1] = root * vx1 - vm1
        ch[CS_WAVE_S] = us0 - 2.0 * fs0 / root
        ch[CS_WAVE_S + 1] = us1 - 2.0 * fs1 / root
        ch[CS_WAVE_ENERGY] += dt * (fm0 * vx0 + fm1 * vx1 - fs0 * vd0 - fs1 * vd1)
        ch[CS_XSD] += vd0 * dt
        ch[CS_XSD + 1] += vd1 * dt
    # -- the network's ports (both controllers and the channel): observed; TDPA's
    # dampers act there where the exchange is not motion forward and force back
    network = mode if not own else MODE_NONE
    dm = passivity_port(
        out, O_TAU_MASTER, y, 0, dt, from_slave[K_ENERGY],
        ch[CS_E_IN_M : CS_E_IN_M + 1], ch[CS_E_OUT_M : CS_E_OUT_M + 1], network,
    )  # fmt: skip
    ds = passivity_port(
        out, O_TAU_SLAVE, y, 4, dt, from_master[K_ENERGY],
        ch[CS_E_IN_S : CS_E_IN_S + 1], ch[CS_E_OUT_S : CS_E_OUT_S + 1], network,
    )  # fmt: skip
    ch[CS_DISSIPATED_M] += dm
    ch[CS_DISSIPATED_S] += ds
    if dm > 0.0 or ds > 0.0:  # T = J^-T tau again, for the log
        for side in range(2):
            jo = M_JM if side == 0 else M_JS
            to = O_TAU_MASTER if side == 0 else O_TAU_SLAVE
            fo = O_T1 if side == 0 else O_T2
            j00, j01, j10, j11 = saved[jo], saved[jo + 1], saved[jo + 2], saved[jo + 3]
            det = j00 * j11 - j01 * j10
            # J^T T = tau: T = (J^T)^-1 tau
            out[fo] = (j11 * out[to] - j10 * out[to + 1]) / det
            out[fo + 1] = (-j01 * out[to] + j00 * out[to + 1]) / det
    ch[CS_TICK] = float(n + 1)


def channel_loop(controller_loop):
    """The loop of :mod:`teleop_gym.model.loop` with both sites of ``controller_loop``'s
    tick (made once per process, cached on disk under the loop's name + ``_channel``)."""
    return derived_loop(controller_loop, "_channel", _make_channel_loop)


def _site(params, state, arm_master, arm_slave, y, meas, dt, out):
    """One site's tick: the controller's ``tick`` bound, compiled once as a function of
    its own (the two sites call it; inlining it twice would double the compile)."""
    tick(params, state, arm_master, arm_slave, y, meas, dt, out)  # noqa: F821 (bound)


def _make_channel_loop(controller_loop, name: str):
    site = kernel(bind(_site, name + "_site", tick=bound_tick(controller_loop)))
    site_tick = kernel(bind(_channel_tick, name + "_tick", tick=site))
    return make_loop(site_tick, name)


def bound_tick(loop):
    """The controller's tick that :func:`teleop_gym.model.loop.make_loop` bound into ``loop``."""
    return getattr(loop, "py_func", loop).__globals__["tick"]
