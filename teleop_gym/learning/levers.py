"""The lever laws that AssistedGoal's baselines, oracles and learners share
(docs/scoring.md, "Goal inference"), and the entries of the goal ids' observation they
read, by name.

The four levers are the velocity field's pull and drive and a force on the target
system (docs/envs/AssistedGoal.md). :func:`speed_levers` moves the slave along the
contour at a speed; :func:`goal_action` takes it an arc in a time (the oracle's goal
law); :func:`follower_action` amplifies what the human does (the power assist);
:func:`blend` arbitrates two sets of levers by a belief's confidence.
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.envs.task import FORCE_SCALE, EpisodeTask

# The goal ids' observation by name: the task's entries, the assist role's (the hand
# force, the levers applied) and the station phase (tests/test_goal.py checks it against
# every goal id's observation_names()).
GOAL_OBSERVATION = (
    *EpisodeTask.observation_names,
    "FH_x",
    "FH_y",
    "lever_normal",
    "lever_tangential",
    "lever_u_x",
    "lever_u_y",
    "station_cos",
    "station_sin",
)
_AT = {name: i for i, name in enumerate(GOAL_OBSERVATION)}
TANGENT = slice(_AT["tangent_x"], _AT["tangent_y"] + 1)  # the contour's unit tangent
SPEED_ALONG = _AT["slave_speed_tangential"]  # tanh(v / 2), v in task paces
TIME_LEFT = _AT["time_left"]  # 1.0 at an episode's first observation
HAND = slice(_AT["FH_x"], _AT["FH_y"] + 1)  # tanh(F_H / FORCE_SCALE)
STATION_COS, STATION_SIN = _AT["station_cos"], _AT["station_sin"]  # the phase from station 0


def new_episode(observation, episode_start=None) -> bool:
    """Whether ``observation`` begins an episode: stable-baselines3's ``episode_start``
    flag, or the time left still whole (a policy kept across episodes resets on it)."""
    start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
    return start or float(observation[TIME_LEFT]) >= 1.0


# goal_blend_assist's arbitration (the belief range) and power assist (gain, dead band),
# chosen on the selection seeds (docs/scoring.md); the blend residual's base uses them
BLEND_DEFAULTS = {"low": 0.5, "high": 0.9, "gain": 1.25, "dead": 0.2}


def blend(goal, follow, belief, low, high) -> np.ndarray:
    """Policy blending: the goal's levers in full where the most likely station's
    belief is above ``high``, the follower's below ``low``, linearly between."""
    share = min(max((float(belief.max()) - low) / (high - low), 0.0), 1.0)
    return (share * np.asarray(goal) + (1.0 - share) * np.asarray(follow)).astype(np.float32)


def speed_levers(speed, pace, damping, max_force, observation) -> np.ndarray:
    """The levers that move the slave along the contour (observation 1-2 the tangent)
    at ``speed`` task paces: the field's pull in full, its drive up to the task pace,
    the target force (``damping`` times the speed beyond it) along the tangent, to the
    levers' limits."""
    lever = float(np.clip(speed, -1.0, 1.0))
    action = np.array([1.0, lever, 0.0, 0.0], np.float32)
    force = damping * (speed - lever) * pace
    push = force / max_force * np.asarray(observation[TANGENT], np.float64)
    action[2:4] = push / max(1.0, float(np.abs(push).max()))
    return action


def check_ranges(policy: str, ranges: dict) -> None:
    """Refuse a policy's argument out of its range or not finite, by name:
    ``ranges`` maps each name to ``(value, in range, what is allowed)``; a value of
    None (a default left to the policy) is not checked for finiteness."""
    for key, (value, ok, allowed) in ranges.items():
        if not ok or (value is not None and not math.isfinite(value)):
            raise ConfigError(f"{policy} {key} = {value!r}: expected {allowed}")


def check_follower(gain, dead, gain_name: str, dead_name: str) -> None:
    """Refuse a power assist's gain (> 0) or dead band (>= 0) out of range, by name."""
    if not (math.isfinite(gain) and gain > 0) or not (math.isfinite(dead) and dead >= 0):
        raise ConfigError(
            f"{gain_name} = {gain!r}, {dead_name} = {dead!r}: "
            "expected a gain > 0 and a dead band >= 0"
        )


def tangential_speed(observation) -> float:
    """The slave's speed along the contour in task paces (observation 5, ``tanh(v / 2)``)."""
    return 2.0 * math.atanh(float(np.clip(observation[SPEED_ALONG], -0.999, 0.999)))


def hand_along(observation) -> float:
    """The hand force [N] along the contour's tangent in the task's direction
    (observation 15-16, ``tanh(F / FORCE_SCALE)``, on the tangent 1-2)."""
    tangent = np.asarray(observation[TANGENT], np.float64)
    hand = FORCE_SCALE * np.arctanh(
        np.clip(np.asarray(observation[HAND], np.float64), -0.999, 0.999)
    )
    return float(hand @ tangent)


def follower_action(observation, gain, dead, pace, damping, max_force) -> np.ndarray:
    """The power assist's levers (``boosted_follower``): :func:`speed_levers` at the
    slave's tangential speed (observation 5, in task paces) times ``gain``, none below
    ``dead`` paces."""
    measured = tangential_speed(observation)  # paces
    speed = gain * measured if abs(measured) > dead else 0.0
    return speed_levers(speed, pace, damping, max_force, observation)


def blend_follower(f, observation) -> np.ndarray:
    """The power assist's levers (:func:`follower_action`) with goal_blend_assist's
    gain and dead band (:data:`BLEND_DEFAULTS`), for the task of filter ``f`` (a
    :class:`teleop_gym.learning.goal_inference.GoalInferenceAssist`)."""
    d = BLEND_DEFAULTS
    return follower_action(observation, d["gain"], d["dead"], f.pace, f.damping, f.max_force)


def goal_action(arc, goal_time, pace, damping, max_force, observation) -> np.ndarray:
    """The levers that take the slave ``arc`` [m] along the contour at the speed
    ``arc / goal_time`` (:func:`speed_levers`)."""
    return speed_levers(arc / goal_time / pace, pace, damping, max_force, observation)
