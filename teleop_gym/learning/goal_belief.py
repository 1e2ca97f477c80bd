"""What a learned assist of AssistedGoal sees and how it acts
(docs/reports/2026-12-24-assistedgoal-learners.md, "A learner with the station memory";
docs/training.md, "Imitation").

The learner acts on the goal filter's belief (:class:`GoalBelief`, the filter of
:class:`teleop_gym.learning.goal_inference.GoalInferenceAssist` run on each observation)
and adds a residual to the filter's own levers (residual policy learning for shared
autonomy, Schaff and Walter 2020): the belief is its memory of the episode (which
stations the human went past or held at), a recurrent state computed by a fixed
Bayesian filter rather than learned. :class:`teleop_gym.learning.station_memory.StationMemory`
adds what the hand did at each station (its dwell, its pushes, the stations pushed on
from), and :class:`GoalStationWrapper` an action over goals: which station to drive to,
the oracle's goal law driving. The training files' ``wrapper`` names
(:data:`WRAPPERS`) make these from an env, and a model's card makes its policy.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.goal_inference import GoalInferenceAssist
from teleop_gym.learning.levers import (
    BLEND_DEFAULTS,
    TIME_LEFT,
    blend,
    blend_follower,
    goal_action,
    hand_along,
    tangential_speed,
)
from teleop_gym.learning.station_memory import StationMemory


class GoalBelief:
    """The filter of :class:`GoalInferenceAssist` run on each observation, and what a
    learned assist sees of it: the observation, then (:attr:`names`) the filter's own
    levers (4), each station's belief and arc from the slave over half the contour,
    the stations in the order of their arcs (2 per station), the belief's median arc
    over half the contour, the chance that the goal is ahead along the task's
    direction and the chance that it is where the slave is (3); with ``memory``, then
    :class:`StationMemory`'s features (7 and 1 per station); the stations in the order
    of :meth:`order`."""

    def __init__(self, env, memory: bool = False, **options):
        self.filter = GoalInferenceAssist(env, **options)
        self.half = math.pi * self.filter.radius  # [m] half the contour's arc
        n = self.filter.stations
        human = env.config["operator"].get("human", {})
        self.memory = (
            StationMemory(
                n,
                float(env.config["dt_agent"]),
                self.filter.dead,
                self.filter.near,
                reach=float(human.get("release_tolerance", 0.15)),
            )
            if memory
            else None
        )
        self.names = (
            [f"assist_{k}" for k in ("normal", "tangential", "u_x", "u_y")]
            + [f"station_{i}_{q}" for i in range(n) for q in ("belief", "arc")]
            + ["belief_median_arc", "belief_ahead", "belief_here"]
            + (self.memory.names if memory else [])
        )

    @property
    def size(self) -> int:
        return len(self.names)

    def order(self, gaps) -> np.ndarray:
        """The stations in the order the learner sees them: by their arcs from the slave
        (0 the farthest back); with the memory, anchored on the nearest station, which
        is always third with three or more stations (two behind it, the rest ahead
        along the task's direction: three of six), so that no index jumps where the
        slave stops at a station and the one opposite wraps from behind to ahead."""
        gaps = np.asarray(gaps, np.float64)
        if self.memory is None:
            return np.argsort(gaps)
        n = self.filter.stations
        spacing = 2.0 * self.half / n
        nearest = int(np.argmin(np.abs(gaps)))
        key = (gaps - gaps[nearest] + 2.5 * spacing) % (n * spacing)
        return np.argsort(key)

    def blend_levers(self, observation, levers):
        """``goal_blend_assist``'s levers (:data:`BLEND_DEFAULTS`) from the filter's
        ``levers`` after :meth:`observe`: the same arithmetic as :class:`GoalBlendAssist`."""
        f, d = self.filter, BLEND_DEFAULTS
        return blend(levers, blend_follower(f, observation), f.belief, d["low"], d["high"])

    def observe(self, observation, start: bool) -> tuple[np.ndarray, np.ndarray]:
        """(the observation with the belief's entries, the filter's levers)."""
        f = self.filter
        if start or f.belief is None:
            f.reset()
            if self.memory is not None:
                self.memory.reset()
        gaps = f.update(observation)
        levers = f.act(observation, gaps)
        order = self.order(gaps)
        stations = np.stack([f.belief[order], gaps[order] / self.half], 1).ravel()
        summary = [
            f.target / self.half,
            float(f.belief[gaps > f.near].sum()),
            float(f.belief[np.abs(gaps) <= f.near].sum()),
        ]
        parts = [levers, stations, summary]
        if self.memory is not None:
            self.memory.update(hand_along(observation), tangential_speed(observation), gaps)
            parts.append(self.memory.features(order))
        extra = np.concatenate(parts)
        return np.concatenate([np.asarray(observation, np.float64), extra]).astype(
            np.float32
        ), levers


def residual_action(residual, levers) -> np.ndarray:
    """The filter's levers plus the learned residual, within the action box."""
    return np.clip(np.asarray(levers, np.float64) + np.asarray(residual, np.float64), -1, 1).astype(
        np.float32
    )


# what a learner's levers are added to: the filter's (a residual), nothing (the levers
# themselves) or goal_blend_assist's (a residual on the blend)
BASES = ("filter", "none", "blend")


def resolve_base(residual: bool, base: str | None, who: str) -> str:
    """The base of :data:`BASES` a wrapper or policy adds to: ``base``, or by the older
    flag ``residual`` the filter's levers (True) or none (False); refused by name."""
    base = base if base is not None else ("filter" if residual else "none")
    if base not in BASES:
        raise ConfigError(f"{who} base = {base!r}; allowed: {list(BASES)}")
    return base


def base_levers(belief: GoalBelief, base: str, observation, levers) -> np.ndarray:
    """The levers a learner's output is added to (:data:`BASES`), after ``observe``."""
    if base == "blend":
        return belief.blend_levers(observation, levers)
    return np.zeros(4, np.float32) if base == "none" else levers


class GoalBeliefWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """An AssistedGoal env as a learner on the filter sees it: the observation with
    :class:`GoalBelief`'s entries; the action a residual added to the filter's levers
    (:func:`residual_action`, ``wrapper: goal_belief`` in a training file), with
    ``residual=False`` (``wrapper: goal_direct``) the four levers themselves, or with
    ``base="blend"`` (``wrapper: goal_blend_residual``) a residual added to
    ``goal_blend_assist``'s levers; ``memory=True`` adds :class:`StationMemory`'s
    entries (``wrapper: goal_station_residual``, on the blend). Reward, ends and info
    are the env's.

    :param env: an AssistedGoal environment
    :param residual: the action is a residual on the base's levers (False: the levers)
    :param base: the levers the residual is added to (:data:`BASES`; None: the filter's)
    :param memory: add :class:`StationMemory`'s entries to the observation
    """

    def __init__(self, env, residual: bool = True, base: str | None = None, memory: bool = False):
        gym.utils.RecordConstructorArgs.__init__(self, residual=residual, base=base, memory=memory)
        gym.Wrapper.__init__(self, env)
        self.belief = GoalBelief(env.unwrapped, memory=memory)
        self.base = resolve_base(residual, base, "GoalBeliefWrapper")
        size = env.observation_space.shape[0] + self.belief.size
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (size,), np.float32)
        self.levers = np.zeros(4, np.float32)

    def _seen(self, observation, start: bool):
        seen, levers = self.belief.observe(observation, start=start)
        self.levers = base_levers(self.belief, self.base, observation, levers)
        return np.clip(seen, -1.0, 1.0)

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        return self._seen(observation, True), info

    def step(self, action):
        action = np.asarray(action, np.float64)
        if action.shape != (4,) or not np.all(np.isfinite(action)):
            raise ValueError(f"action {action.tolist()}: expected 4 finite values in [-1, 1]")
        levers = residual_action(np.clip(action, -1.0, 1.0), self.levers)
        observation, reward, terminated, truncated, info = self.env.step(levers)
        return self._seen(observation, False), reward, terminated, truncated, info


class GoalResidualPolicy:
    """A model trained on :class:`GoalBeliefWrapper`, as a policy of the plain env: it
    keeps its own filter and adds the model's residual to the ``base`` levers
    (:data:`BASES`; ``residual=False``: none, the model's levers themselves), with
    ``memory`` :class:`StationMemory`'s entries in what the model sees.

    :param model: the stable-baselines3 model trained on the wrapper
    :param env: the plain AssistedGoal environment it acts in (unwrapped)
    :param residual: as :class:`GoalBeliefWrapper`'s
    :param base: as :class:`GoalBeliefWrapper`'s
    :param memory: as :class:`GoalBeliefWrapper`'s
    """

    def __init__(
        self, model, env, residual: bool = True, base: str | None = None, memory: bool = False
    ):
        self.model, self.belief = model, GoalBelief(env, memory=memory)
        self.base = resolve_base(residual, base, "GoalResidualPolicy")

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        start = start or float(observation[TIME_LEFT]) >= 1.0
        seen, levers = self.belief.observe(observation, start)
        out, _ = self.model.predict(np.clip(seen, -1.0, 1.0), deterministic=deterministic)
        return residual_action(out, base_levers(self.belief, self.base, observation, levers)), state


def station_levers(belief: GoalBelief, observation, choice: int) -> np.ndarray:
    """The levers that drive to station ``choice`` in the order the learner sees the
    stations (:meth:`GoalBelief.order`, after :meth:`GoalBelief.observe`; with the
    memory 2 is the nearest), with the oracle's goal law (:func:`goal_action`)."""
    f = belief.filter
    choice = int(choice)
    if not 0 <= choice < f.stations:
        raise ValueError(f"station choice {choice}: expected an integer in [0, {f.stations})")
    gaps = f.gaps(observation)
    arc = float(gaps[belief.order(gaps)[choice]])
    return goal_action(arc, f.goal_time, f.pace, f.damping, f.max_force, observation)


def station_choice(belief: GoalBelief, observation, arc: float) -> int:
    """The choice (:func:`station_levers`) of the station nearest ``arc`` [m]: what a
    teacher that drives to ``arc`` chose."""
    gaps = belief.filter.gaps(observation)
    return int(np.argmin(np.abs(gaps[belief.order(gaps)] - float(arc))))


class GoalStationWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """An AssistedGoal env with an action of goals (``wrapper: goal_station_choice``):
    the learner sees :class:`GoalBelief`'s entries with the station memory (55) and
    chooses, ``Discrete(stations)``, which station to drive to, in the order of
    :meth:`GoalBelief.order` (the nearest station third, two behind it, three ahead);
    the oracle's goal law drives there (:func:`station_levers`). Acting over goals
    rather than levers is how hindsight optimisation for shared autonomy acts (Javdani
    et al. 2015): what is learned is the decision, the driving is the goal law's.
    Reward, ends and info are the env's."""

    def __init__(self, env):
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)
        self.belief = GoalBelief(env.unwrapped, memory=True)
        size = env.observation_space.shape[0] + self.belief.size
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (size,), np.float32)
        self.action_space = gym.spaces.Discrete(self.belief.filter.stations)
        self.observation = None

    def _seen(self, observation, start: bool):
        self.observation = observation
        seen, _ = self.belief.observe(observation, start=start)
        return np.clip(seen, -1.0, 1.0)

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        return self._seen(observation, True), info

    def step(self, action):
        choice = np.asarray(action)
        if choice.size != 1 or not float(choice.reshape(-1)[0]).is_integer():
            raise ValueError(f"action {choice.tolist()}: expected one station choice, an integer")
        levers = station_levers(self.belief, self.observation, int(choice.reshape(-1)[0]))
        observation, reward, terminated, truncated, info = self.env.step(levers)
        return self._seen(observation, False), reward, terminated, truncated, info


ARBITRATION_KEYS = ("low", "high")


def check_arbitration(arbitration, where: str = "arbitration"):
    """``arbitration`` (None, or a mapping of ``low`` and ``high``, ``0 <= low < high <=
    1``: the confidence range of :class:`GoalStationPolicy`'s hand-over) checked, as a
    dict of floats or None; anything else is refused, naming the value."""
    if arbitration is None:
        return None
    if not isinstance(arbitration, dict) or set(arbitration) != set(ARBITRATION_KEYS):
        raise ConfigError(
            f"{where} = {arbitration!r}: expected null or a mapping of exactly "
            f"{list(ARBITRATION_KEYS)} (the confidence range of the hand-over)"
        )
    values = {}
    for key in ARBITRATION_KEYS:
        value = arbitration[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}.{key} = {value!r}: expected a number in [0, 1]")
        values[key] = float(value)
    if not 0.0 <= values["low"] < values["high"] <= 1.0:  # NaN fails it too
        raise ConfigError(
            f"{where} low = {values['low']!r}, high = {values['high']!r}: expected "
            "0 <= low < high <= 1"
        )
    return values


class GoalStationPolicy:
    """A model trained on :class:`GoalStationWrapper`, as a policy of the plain env: it
    keeps its own filter and memory and drives to the station the model chooses.

    With ``arbitration`` (``{"low": l, "high": h}``, a card's key) it hands over to the
    power assist where the model is unsure (docs/training.md, "The hand-over"): its
    confidence is the largest probability of its choice distribution (for an ensemble,
    the softmax of the members' mean logits), and the levers are the station's in full
    above ``h``, the follower's (:func:`blend_follower`, as goal_blend_assist follows)
    below ``l``, linearly between: policy blending (Dragan and Srinivasa 2013) with the
    learner's own confidence in place of a filter's. Where an ensemble's members
    disagree, a student is off what it was taught (Menda et al. 2019, EnsembleDAgger),
    and the hand it does not read is followed."""

    def __init__(self, model, env, arbitration=None):
        self.model, self.belief = model, GoalBelief(env, memory=True)
        self.arbitration = check_arbitration(arbitration)
        self.seen, self.choice, self.confidence = None, None, None

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        start = start or float(observation[TIME_LEFT]) >= 1.0
        seen, _ = self.belief.observe(observation, start)
        self.seen = np.clip(seen, -1.0, 1.0)  # what it saw and chose: kept for a look inside
        if self.arbitration is None:
            choice, _ = self.model.predict(self.seen, deterministic=deterministic)
            self.choice = int(np.asarray(choice).reshape(-1)[0])
            return station_levers(self.belief, observation, self.choice), state
        self.choice, probabilities = self._choose(deterministic)
        self.confidence = float(probabilities.max())
        levers = station_levers(self.belief, observation, self.choice)
        follow = blend_follower(self.belief.filter, observation)
        a = self.arbitration
        return blend(levers, follow, probabilities, a["low"], a["high"]), state

    def _choose(self, deterministic: bool) -> tuple[int, np.ndarray]:
        """(the choice, as the model's ``predict`` makes it, and the model's choice
        distribution) at what it saw, from one forward pass."""
        import torch

        policy = self.model.policy
        with torch.no_grad():
            seen, _ = policy.obs_to_tensor(self.seen)
            distribution = policy.get_distribution(seen)
            choice = distribution.get_actions(deterministic=deterministic)
        probabilities = distribution.distribution.probs[0].cpu().numpy()
        return int(choice.reshape(-1)[0]), probabilities


# none: the env as it is; goal_belief: the filter's belief seen, a residual on its
# levers; goal_direct: the belief seen, the levers put out directly (the DAgger student
# of v0); goal_blend_residual: the belief seen, a residual on goal_blend_assist's levers;
# goal_station_residual: that, and the station memory seen; each: (base, memory);
# goal_station_choice: the belief and the memory seen, the action a station to drive to
WRAPPERS = {
    "none": None,
    "goal_belief": ("filter", False),
    "goal_direct": ("none", False),
    "goal_blend_residual": ("blend", False),
    "goal_station_residual": ("blend", True),
    "goal_station_choice": "stations",
}


def wrap_env(env, name: str):
    """The env as a training file's ``wrapper`` names it."""
    if name not in WRAPPERS:
        raise ConfigError(f"wrapper = {name!r}; allowed: {list(WRAPPERS)}")
    if name == "none":
        return env
    if name == "goal_station_choice":
        return GoalStationWrapper(env)
    base, memory = WRAPPERS[name]
    return GoalBeliefWrapper(env, base=base, memory=memory)


def card_policy(model, env, card: dict):
    """A model as a policy of the plain env by what its card says (its ``wrapper`` and
    ``arbitration``): what ``make_policy`` and the suites' runner load a model with."""
    return wrap_policy(model, env, card.get("wrapper", "none"), card.get("arbitration"))


def wrap_policy(model, env, name: str, arbitration=None):
    """A model trained with ``wrapper`` as a policy of the plain env; ``arbitration``
    (a card's key, station choosers only): :class:`GoalStationPolicy`'s hand-over."""
    if name not in WRAPPERS:
        raise ConfigError(f"a model card's wrapper = {name!r}; allowed: {list(WRAPPERS)}")
    if arbitration is not None and name != "goal_station_choice":
        raise ConfigError(
            f"a model card's arbitration = {arbitration!r} with wrapper {name!r}: the "
            "hand-over is a station chooser's (wrapper goal_station_choice)"
        )
    if name == "none":
        return model
    if name == "goal_station_choice":
        return GoalStationPolicy(model, env, arbitration)
    base, memory = WRAPPERS[name]
    return GoalResidualPolicy(model, env, base=base, memory=memory)
