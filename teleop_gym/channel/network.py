"""The channel between the sites as configured (``channel:`` of a config, docs/configuration.md).

:class:`Channel` checks the configuration, fills the channel's parameter vector and
its state (:mod:`teleop_gym.channel.indices`), and reads back what the channel did:
the packets sent and lost, the energy each port took in and put out, and what the
passivity tools dissipated (:meth:`Channel.metrics`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from teleop_gym.channel.indices import (
    B_HELD,
    B_LATEST,
    B_LOST,
    B_RNG,
    B_SENT,
    B_SLOTS,
    CHANNEL_PARAMETERS,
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
    CS_HEADER,
    CS_OFFSET,
    CS_TICK,
    CS_WAVE_ENERGY,
    EXCHANGES,
    K_ENERGY,
    K_F,
    K_Q,
    K_QD,
    K_WAVE,
    K_X,
    K_XD,
    LCG_M,
    MODES,
    PACKET_SIZE,
    block_size,
)
from teleop_gym.controllers.layout import PARAMETER_SIZE, STATE_SIZE
from teleop_gym.core.config import ConfigError

MAX_DELAY = 2.0  # [s] the longest delay + jitter a channel may hold
MIN_RATE = 1.0  # [Hz] the fewest packets a site may send a second (a haptic channel)
# [N/m] the stiffest master-site spring: 5e4 holds with MIF and UMIF per arm at 10 ms
# (docs/delay.md); at 1e6 both run away within 0.05 s
MAX_POSITION_COUPLING = 1e5
CHANNEL_DEFAULTS = {
    "delay": 0.0,  # [s] one way, each direction
    "jitter": 0.0,  # [s] a packet's extra delay, uniform in [0, jitter]
    "loss": 0.0,  # a packet's loss probability (in the good state with a burst)
    # Gilbert-Elliott bursts: per packet the chance to enter the bad state, to leave it,
    # and the loss in it (enter 0: no bursts)
    "burst": {"enter": 0.0, "exit": 0.25, "loss": 1.0},
    "rate": None,  # [Hz] packets a site sends per second; null: one every tick
    "passivity": "none",  # none | wave | tdpa
    "wave_impedance": 10.0,  # b [N s/m] of the wave variables
    "wave_filter": None,  # [Hz] a first-order low-pass on the received waves; null: none
    "two_sites": False,  # two sites where the channel is not perfect; true: always
    # [N/m] with tdpa and the motion forward (MIF, UMIF per arm): the master site's spring
    # to the slave's position as received, inside the master port's observer (docs/delay.md)
    "position_coupling": 0.0,
}
BURST_DEFAULTS = CHANNEL_DEFAULTS["burst"]


def _number(key: str, value, low: float, high: float, allowed: str, closed=True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"channel.{key} = {value!r} is not allowed: expected {allowed}")
    value = float(value)
    ok = math.isfinite(value) and low <= value and (value <= high if closed else value < high)
    if not ok:
        raise ConfigError(f"channel.{key} = {value!r} is not allowed: expected {allowed}")
    return value


@functools.lru_cache(maxsize=64)
def _held_block_start(channel: Channel, dt: float, direction: str) -> int:
    """Where a direction's block starts in the state (a channel is frozen: its ring's
    size is fixed)."""
    if direction not in ("forward", "back"):
        raise ValueError(f"direction = {direction!r}: expected 'forward' or 'back'")
    size = block_size(channel.capacity(dt))
    return 2 * STATE_SIZE + CS_HEADER + (0 if direction == "forward" else size)


@dataclass(frozen=True)
class Channel:
    """One channel between master and slave: the same in both directions."""

    delay: float = 0.0
    jitter: float = 0.0
    loss: float = 0.0
    burst: tuple | None = None  # (enter, exit, loss)
    rate: float | None = None
    passivity: str = "none"
    wave_impedance: float = 10.0
    two_sites: bool = False
    wave_filter: float | None = None
    position_coupling: float = 0.0

    @classmethod
    def from_config(cls, config: dict | None) -> Channel:
        """A channel from ``channel:`` of a config; unknown keys and bad values are named."""
        config = dict(config or {})
        unknown = sorted(set(config) - set(CHANNEL_DEFAULTS))
        if unknown:
            raise ConfigError(
                f"unknown channel key(s) {unknown}; allowed: {sorted(CHANNEL_DEFAULTS)}"
            )
        c = {**CHANNEL_DEFAULTS, **config}
        delay = _number("delay", c["delay"], 0.0, MAX_DELAY, f"seconds in [0, {MAX_DELAY}]")
        jitter = _number("jitter", c["jitter"], 0.0, MAX_DELAY, f"seconds in [0, {MAX_DELAY}]")
        if delay + jitter > MAX_DELAY:
            raise ConfigError(
                f"channel.delay + channel.jitter = {delay + jitter:g} s: at most {MAX_DELAY} s"
            )
        loss = _number("loss", c["loss"], 0.0, 1.0, "a probability in [0, 1)", closed=False)
        burst = c["burst"]
        if burst is not None:
            if not isinstance(burst, dict):
                raise ConfigError(
                    f"channel.burst = {burst!r} is not allowed: expected a mapping "
                    f"with keys {sorted(BURST_DEFAULTS)}"
                )
            bad = sorted(set(burst) - set(BURST_DEFAULTS))
            if bad:
                raise ConfigError(
                    f"unknown channel.burst key(s) {bad}; allowed: {sorted(BURST_DEFAULTS)}"
                )
            b = {**BURST_DEFAULTS, **burst}
            burst = (
                _number("burst.enter", b["enter"], 0.0, 1.0, "a probability in [0, 1]"),
                _number("burst.exit", b["exit"], 0.0, 1.0, "a probability in (0, 1]"),
                _number("burst.loss", b["loss"], 0.0, 1.0, "a probability in [0, 1]"),
            )
            if burst[1] == 0.0:
                raise ConfigError(
                    "channel.burst.exit = 0 is not allowed: a burst must end (a probability "
                    "in (0, 1])"
                )
            if burst[0] == 0.0:
                burst = None  # no bursts
        rate = c["rate"]
        if rate is not None:
            rate = _number(
                "rate", rate, MIN_RATE, math.inf, f"packets per second >= {MIN_RATE:g}, or null"
            )
        if c["passivity"] not in MODES:
            raise ConfigError(
                f"channel.passivity = {c['passivity']!r} is not allowed: expected one of "
                f"{list(MODES)}"
            )
        b = _number("wave_impedance", c["wave_impedance"], 0.0, math.inf, "b > 0 [N s/m]")
        if b == 0.0:
            raise ConfigError("channel.wave_impedance = 0 is not allowed: expected b > 0 [N s/m]")
        if not isinstance(c["two_sites"], bool):
            raise ConfigError(
                f"channel.two_sites = {c['two_sites']!r} is not allowed: expected true or false"
            )
        wave_filter = c["wave_filter"]
        if wave_filter is not None:
            wave_filter = _number("wave_filter", wave_filter, 0.0, math.inf, "a cutoff > 0 [Hz]")
            if wave_filter == 0.0:
                raise ConfigError("channel.wave_filter = 0 is not allowed: a cutoff > 0 [Hz]")
        coupling = _number(
            "position_coupling",
            c["position_coupling"],
            0.0,
            MAX_POSITION_COUPLING,
            f"a stiffness in [0, {MAX_POSITION_COUPLING:g}] [N/m]",
        )
        if coupling > 0.0 and c["passivity"] != "tdpa":
            raise ConfigError(
                f"channel.position_coupling = {coupling:g} N/m is not allowed with passivity "
                f"{c['passivity']!r}: the spring sits inside TDPA's master port (passivity: "
                "tdpa), or 0"
            )
        return cls(
            delay, jitter, loss, burst, rate, c["passivity"], b, c["two_sites"], wave_filter,
            coupling,
        )  # fmt: skip

    @property
    def perfect(self) -> bool:
        """No delay, jitter or loss, a packet every tick and no passivity tool."""
        return (
            self.delay == 0.0
            and self.jitter == 0.0
            and self.loss == 0.0
            and self.burst is None
            and self.rate is None
            and self.passivity == "none"
        )

    @property
    def active(self) -> bool:
        """Whether the loop runs two sites (:mod:`teleop_gym.channel.sites`): wherever the
        channel is not perfect, or where ``two_sites`` asks for it."""
        return self.two_sites or not self.perfect

    def ticks(self, seconds: float, dt: float) -> int:
        return int(round(seconds / dt))

    def check(self, controller, dt: float) -> None:
        """Raise ValueError where this channel cannot run with ``controller`` at ``dt``."""
        exchange = controller.channel_exchange
        if self.passivity == "wave" and exchange != "motion-force":
            raise ConfigError(
                f"channel.passivity = 'wave' with controller {controller.name!r}: waves carry "
                "the master's motion forward and the slave's force back, and its sites "
                f"exchange {exchange} ({controller.name} does not measure F_E or its slave "
                "does not follow the master's motion); use 'tdpa' (docs/model.md section 10)"
            )
        if self.passivity == "wave" and controller.estimates_environment_force:
            raise ConfigError(
                f"channel.passivity = 'wave' with controller {controller.name!r} per arm: "
                "the wave port at the slave needs its force, and this slave's F_E is an "
                "estimate built from how it tracks the wave's own command (a loop that ran "
                "away within 5 ms at zero delay); use 'tdpa' (docs/model.md section 10)"
            )
        if self.position_coupling > 0.0 and exchange != "motion-force":
            raise ConfigError(
                f"channel.position_coupling = {self.position_coupling:g} N/m with controller "
                f"{controller.name!r}: the spring is the master site's, where the motion goes "
                f"forward and the force back (MIF, UMIF per arm), and its sites exchange "
                f"{exchange}; use 0"
            )
        if self.rate is not None and self.rate > 1.0 / dt * (1 + 1e-9):
            raise ConfigError(
                f"channel.rate = {self.rate:g} Hz is not allowed: at most one packet a tick "
                f"({1.0 / dt:g} Hz at dt_control = {dt:g} s)"
            )

    def capacity(self, dt: float) -> int:
        """Ring slots: more than the longest delay in ticks (a power of two)."""
        longest = self.ticks(self.delay, dt) + self.ticks(self.jitter, dt) + 2
        return 1 << max(3, longest.bit_length())

    def parameter_vector(self, controller, dt: float) -> np.ndarray:
        cp = np.zeros(CHANNEL_PARAMETERS)
        cp[CP_DELAY] = self.ticks(self.delay, dt)
        cp[CP_JITTER] = self.ticks(self.jitter, dt)
        cp[CP_LOSS] = self.loss
        if self.burst is not None:
            cp[CP_ENTER], cp[CP_EXIT], cp[CP_BAD_LOSS] = self.burst
        cp[CP_PERIOD] = 1 if self.rate is None else max(1, int(round(1.0 / (self.rate * dt))))
        cp[CP_MODE] = MODES[self.passivity]
        cp[CP_WAVE_B] = self.wave_impedance
        cp[CP_WAVE_FILTER] = (
            1.0 if self.wave_filter is None else -math.expm1(-2 * math.pi * self.wave_filter * dt)
        )
        cp[CP_CAPACITY] = self.capacity(dt)
        cp[CP_EXCHANGE] = EXCHANGES[controller.channel_exchange]
        cp[CP_COUPLING] = self.position_coupling
        cp[CP_FE_ESTIMATED] = 1.0 if controller.estimates_environment_force else 0.0
        return cp

    def set_delay(self, params: np.ndarray, seconds: float, dt: float) -> None:
        """The one-way delay in ``params`` (the controller's, then the channel's) from the
        next tick on; at most this channel's ``delay``, which sized its ring."""
        if not (math.isfinite(seconds) and 0.0 <= seconds <= self.delay + 1e-12):
            raise ConfigError(
                f"channel delay = {seconds!r} s is not allowed: expected a delay in "
                f"[0, {self.delay:g}] s (the configured channel.delay sizes the ring)"
            )
        params[PARAMETER_SIZE + CP_DELAY] = self.ticks(seconds, dt)

    def initial_state(self, controller_state: np.ndarray, dt: float, rng) -> np.ndarray:
        """Both sites' controller states (copies of one) and the channel's, its two
        generators seeded from ``rng`` (where the channel draws at all)."""
        size = block_size(self.capacity(dt))
        state = np.zeros(2 * STATE_SIZE + CS_HEADER + 2 * size)
        state[0:STATE_SIZE] = controller_state
        state[STATE_SIZE : 2 * STATE_SIZE] = controller_state
        draws = self.jitter > 0 or self.loss > 0 or self.burst is not None
        seeds = rng.integers(0, LCG_M, size=2) if (draws and rng is not None) else (1, 2)
        for d in range(2):
            block = 2 * STATE_SIZE + CS_HEADER + d * size
            state[block + B_RNG] = float(seeds[d])
            state[block + B_LATEST] = -1.0
            slots = state[block + B_SLOTS : block + B_SLOTS + 2 * self.capacity(dt)]
            slots[0::2] = -1.0  # no packet due
        return state

    def held_packet(self, state: np.ndarray, dt: float, direction: str):
        """(the tick the held packet was sent at, the packet itself: a view into
        ``state`` of ``PACKET_SIZE`` entries in the ``K_`` layout): :meth:`held` without
        its copies, for the master site's observation at every step."""
        start = _held_block_start(self, dt, direction)
        packet = state[start + B_HELD : start + B_HELD + PACKET_SIZE]
        return int(state[start + B_LATEST]), packet

    def held_offsets(self, dt: float, direction: str) -> tuple[int, int]:
        """Where :meth:`held_packet` reads in the state: the packet's first entry and
        the tick it was sent at (for a compiled step that reads them itself)."""
        start = _held_block_start(self, dt, direction)
        return start + B_HELD, start + B_LATEST

    def held(self, state: np.ndarray, dt: float, direction: str) -> dict:
        """The packet a site holds now: ``direction`` ``forward`` (what the slave site has
        of the master) or ``back`` (what the master site has of the slave); ``sent`` is
        the tick it was sent at (-1: only the start's handshake so far)."""
        sent, packet = self.held_packet(state, dt, direction)
        return {
            "sent": sent,
            "q": packet[K_Q : K_Q + 2].copy(),
            "q_dot": packet[K_QD : K_QD + 2].copy(),
            "x": packet[K_X : K_X + 2].copy(),
            "x_dot": packet[K_XD : K_XD + 2].copy(),
            "force": packet[K_F : K_F + 2].copy(),  # F_H (forward) or F_E (back)
            "wave": packet[K_WAVE : K_WAVE + 2].copy(),
            "energy_in": float(packet[K_ENERGY]),
        }

    def metrics(self, state: np.ndarray, dt: float) -> dict:
        """What the channel did so far: packets, the ports' energies, the dissipation."""
        ch = state[2 * STATE_SIZE :]
        size = block_size(self.capacity(dt))
        blocks = [ch[CS_HEADER + d * size :] for d in range(2)]
        e_in_m, e_out_m = ch[CS_E_IN_M], ch[CS_E_OUT_M]
        e_in_s, e_out_s = ch[CS_E_IN_S], ch[CS_E_OUT_S]
        return {
            "ticks": int(ch[CS_TICK]),
            "packets_sent": int(blocks[0][B_SENT] + blocks[1][B_SENT]),
            "packets_lost": int(blocks[0][B_LOST] + blocks[1][B_LOST]),
            "network_energy": float(e_in_m - e_out_m + e_in_s - e_out_s),
            "energy_in_master": float(e_in_m),
            "energy_out_master": float(e_out_m),
            "energy_in_slave": float(e_in_s),
            "energy_out_slave": float(e_out_s),
            # the channel's own two-port (motion forward, force back; 0 for the others)
            "channel_energy": float(
                ch[CS_C_IN_M] - ch[CS_C_OUT_M] + ch[CS_C_IN_S] - ch[CS_C_OUT_S]
            ),
            "dissipated": float(ch[CS_DISSIPATED_M] + ch[CS_DISSIPATED_S] + ch[CS_C_DISSIPATED]),
            "command_offset": float(np.hypot(ch[CS_OFFSET], ch[CS_OFFSET + 1])),
            "wave_energy": float(ch[CS_WAVE_ENERGY]),
        }
