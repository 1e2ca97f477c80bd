"""Index layout of the channel's parameter and state vectors (:mod:`teleop_gym.channel.sites`).

The channel's parameters follow the controller's (``controllers.layout.PARAMETER_SIZE``);
its state follows the two sites' controller states (``2 * controllers.layout.STATE_SIZE``).
Nothing outside ``teleop_gym.channel`` uses the numbers.
"""

from teleop_gym.core.jit import kernel

# -- parameters (relative to the controller's PARAMETER_SIZE) ---------------------------
CP_DELAY, CP_JITTER, CP_LOSS = 0, 1, 2  # [ticks], [ticks], probability
CP_ENTER, CP_EXIT, CP_BAD_LOSS = 3, 4, 5  # Gilbert-Elliott: good->bad, bad->good, loss when bad
CP_PERIOD, CP_MODE, CP_WAVE_B = 6, 7, 8  # [ticks] between packets, passivity, b [N s/m]
# ring slots (> the longest delay in ticks); the exchange: 1 motion forward and force
# back (the channel's own two-port, docs/model.md 10), 0 any other (the network's)
CP_CAPACITY, CP_EXCHANGE = 9, 10
CP_WAVE_FILTER = 11  # the received waves' first-order low-pass per tick, 1 - exp(-2 pi f dt)
CP_COUPLING = 12  # [N/m] TDPA, motion forward: the master's spring to the slave as received
# 1: the slave measures no F_E; its site sends, and its ports use, its controller's last
# estimate (the state's S_FE_REMOTE), which the master site's controller state receives
CP_FE_ESTIMATED = 13
CHANNEL_PARAMETERS = 14

MODE_NONE, MODE_WAVE, MODE_TDPA = 0.0, 1.0, 2.0
EXCHANGES = {"motion-force": 1.0, "position-position": 0.0, "force-force": 0.0}
MODES = {"none": MODE_NONE, "wave": MODE_WAVE, "tdpa": MODE_TDPA}

# -- a packet: what a site measures, its wave and its port's input energy ---------------
K_Q, K_QD, K_X, K_XD, K_J = 0, 2, 4, 6, 8  # joints, joint rates, x, x', J (row-major)
K_F, K_F_ARM, K_WAVE, K_ENERGY = 12, 14, 16, 18  # F_H or F_E, the arm's force, wave, E_in
PACKET_SIZE = 20

# -- the channel's state (relative to 2 * STATE_SIZE) ------------------------------------
CS_TICK = 0  # the ticks run
CS_E_IN_M, CS_E_OUT_M, CS_E_IN_S, CS_E_OUT_S = 1, 2, 3, 4  # the observer's energies [J]
CS_DISSIPATED_M, CS_DISSIPATED_S = 5, 6  # what the TDPA dampers took out [J]
CS_XSD = 7  # 2: the slave site's motion command from the waves [m]
CS_WAVE_ENERGY = 9  # the wave channel's energy [J]
CS_WAVE_M, CS_WAVE_S = 10, 12  # 2 each: the waves each site sends next (u_m, v_s)
CS_SAVED = 14  # 32: the true measurement (24) and joint state (8) while a site's view is in
CS_OUT_M = 46  # OUTPUT_SIZE: the master site's output
CS_FILTERED_M, CS_FILTERED_S = 72, 74  # 2 each: the received waves filtered (v_m, u_s)
# the channel's own two-port (motion forward, force back): its ports' energies [J], what
# its dampers took out [J], and the slave's command offset the slave's damper made [m]
CS_C_IN_M, CS_C_OUT_M, CS_C_IN_S, CS_C_OUT_S, CS_C_DISSIPATED = 76, 77, 78, 79, 80
CS_OFFSET = 81  # 2
# 2: with an estimated F_E (UMIF per arm), the damper's yield velocity through a low-pass
# of YIELD_TAU [s]: the estimate answers the commanded velocity within a tick, and an
# unfiltered yield rings with it at the packet period (docs/model.md 10)
CS_YIELD = 83
YIELD_TAU = 0.01
CS_HEADER = 90  # then the block of each direction: master -> slave, slave -> master

# a direction's block: generator, Gilbert-Elliott state, counts, the held packet, slots, data
B_RNG, B_BAD, B_SENT, B_LOST, B_LATEST = 0, 1, 2, 3, 4
B_HELD = 5  # PACKET_SIZE
B_SLOTS = B_HELD + PACKET_SIZE  # 2 per slot: (tick due, tick sent); then PACKET_SIZE per slot

# the generator: x <- (a x + c) mod 2^52
LCG_A, LCG_C, LCG_M = 25214903917, 11, 2**52


@kernel(inline=True)
def block_size(capacity):
    """Entries of one direction's block with ``capacity`` ring slots (the kernels' and
    :class:`teleop_gym.channel.Channel`'s)."""
    return B_SLOTS + capacity * (2 + PACKET_SIZE)
