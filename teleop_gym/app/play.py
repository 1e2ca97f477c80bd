"""``teleop-gym play``: a person at the mouse in any id (docs/operators.md).

The person grabs the master's handle as in a haptic demo: a left button pressed over
the master panel (left) of the pygame window takes hold, and while it is held the
cursor pulls the handle through a spring
(:class:`teleop_gym.operators.mouse.MouseOperator`); letting go releases it (the
hand rests, no force). The slave panel (right) shows the world.

In an assist id the person is the human: the id's scripted human stays as the
person's mind (its goals and changes of mind, drawn from the seed), the person's hand
replaces its hand (:mod:`teleop_gym.operators.person`), and the assist is off, a
constant blend of the velocity field, a baseline by name or a trained policy of that
id (a policy of another id is refused, naming both). AssistedGoal's window draws the
stations and rings the goal the person is asked to reach. In an operator id the
person is the agent: the cursor's spring is the action. A channel in the config puts
the person behind the delay (the master panel shows the slave as the master site
knows it). The window shows the time, the contour error and the return so far live;
at the end the episode's log (one row per tick, the simulator's columns) is written
atomically, and the benchmark's metrics and score (docs/scoring.md, in [0, 100]) are
computed from it, with the normalised score where the cell has references;
``--record DIR`` writes the session as a Minari dataset (docs/datasets.md).

``play`` needs a display. Without one (no ``DISPLAY`` or ``WAYLAND_DISPLAY``, or
SDL's ``dummy`` / ``offscreen`` driver) it stops with :class:`NoDisplayError`
unless ``headless=True`` asks for an invisible run of ``seconds`` on purpose.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

from teleop_gym.envs.render import NoWindowError

ENV_ID = "TeleopGym/AssistedContour-v4"  # the current assist id: its levers, the task's reward
GRAB_BUTTON = 1  # the left button holds the handle


class NoDisplayError(NoWindowError):
    """``teleop-gym play`` was started where no window can open (its message says how
    to get one)."""


def display_problem() -> str | None:
    """Why no window can open here (None: one can)."""
    driver = os.environ.get("SDL_VIDEODRIVER", "")
    if driver in ("dummy", "offscreen"):
        return f"SDL_VIDEODRIVER={driver} draws into memory, not a window"
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return "neither DISPLAY nor WAYLAND_DISPLAY is set"
    return None


class Grip:
    """The person's hold on the handle from pygame's mouse events: pressed over the
    master panel takes hold, released lets go; the aim follows the cursor only while
    held (``cursor`` None: the hand is off the handle)."""

    def __init__(self, renderer):
        self.renderer = renderer
        self.held = False
        self.cursor = None
        self.quit = False

    def over_master(self, pixel) -> bool:
        from teleop_gym.envs.render import PANEL, TOP

        return 0 <= pixel[0] < PANEL and TOP <= pixel[1] < TOP + PANEL

    def handle(self, event, pygame) -> None:
        if event.type == pygame.QUIT:
            self.quit = True
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == GRAB_BUTTON:
            if self.over_master(event.pos):
                self.held = True
                self.cursor = self.renderer.to_world(event.pos)
        elif event.type == pygame.MOUSEBUTTONUP and event.button == GRAB_BUTTON:
            self.held, self.cursor = False, None
        elif event.type == pygame.MOUSEMOTION and self.held:
            self.cursor = self.renderer.to_world(event.pos)


def _assistant(env, assist: str | None):
    """The agent's action each step: an assist id's levers from a gamma in [0, 1], a
    policy file, a baseline's name or ``module:Class``; an operator id has none (the
    person is its agent)."""
    from teleop_gym.envs.roles import AssistantRole

    if not isinstance(env.role, AssistantRole):
        if assist not in (None, "", "0", "none"):
            raise ValueError(
                f"--assist {assist!r}: {env.spec.id} is an operator id, whose agent is the "
                "person at the mouse; --assist takes an assist id's policy"
            )
        return None
    try:
        gamma = float(assist or "0")
    except ValueError:
        from teleop_gym.learning.evaluation import make_policy

        policy = make_policy(assist, env)  # a policy of another id is refused here
        return lambda obs: policy.predict(obs, deterministic=True)[0]
    if not 0.0 <= gamma <= 1.0:
        raise ValueError(
            f"--assist {assist!r}: expected a gamma in [0, 1], a policy path, a baseline's "
            "name (teleop-gym list baselines) or module:Class"
        )
    # the assist ids' levers: the field's pull (a0 + 1) / 2 and its drive a1, both at
    # gamma; no correction force
    action = np.array([2.0 * gamma - 1.0, gamma, 0.0, 0.0], np.float32)
    return lambda obs: action


def play_config(config: dict | None, seconds: float | None, **shortcuts) -> dict:
    """The config a session runs: the id's own, ``config`` over it, the shortcuts
    (``controller``, ``world``, ``shape``) given, and ``episode_length`` = ``seconds``
    where given."""
    from teleop_gym.core.config import merge

    out = merge({}, dict(config or {}), "config") if config else {}
    if shortcuts.get("controller") is not None:
        out["controller"] = shortcuts["controller"]
    if shortcuts.get("world") is not None:
        out["world"] = {**out.get("world", {}), "type": shortcuts["world"]}
    if shortcuts.get("shape") is not None:
        out["contour"] = {**out.get("contour", {}), "shape": shortcuts["shape"]}
    if seconds is not None:
        out["episode_length"] = float(seconds)
    return out


def play(
    env_id: str = ENV_ID,
    config: dict | None = None,
    assist: str | None = "0",
    seconds: float | None = None,
    out: str | Path = "play.csv",
    record: str | Path | None = None,
    seed: int = 0,
    render_mode: str = "human",
    events=None,
    person=None,
    headless: bool = False,
    controller: str | None = None,
    world: str | None = None,
    shape: str | None = None,
) -> dict:
    """Run one episode of ``env_id`` with a person at the mouse; returns the final
    metrics (``return``: the episode's summed reward; ``episode_score``: the
    benchmark's metrics, whose ``score`` is in [0, 100]; ``normalised``: the
    normalised score where the cell has references; ``events``: the human's, for an
    assist id).

    :param env_id: any current id. An assist id: the person is the human (the id's
        scripted human as the mind, :mod:`teleop_gym.operators.person`), ``assist``
        drives the levers. An operator id: the person is the agent.
    :param config: overrides of the id's config (a channel, a world, a controller).
    :param assist: a gamma in [0, 1], a policy path, a baseline's name or ``module:Class``.
    :param seconds: the episode's length [s] (None: the id's, which the normalised
        score's references were measured on).
    :param out: the episode's log, one row per tick (CSV, written atomically).
    :param record: a folder: the session is also written there as a Minari dataset
        (:func:`teleop_gym.learning.datasets.write_dataset`).
    :param seed: the episode's seed (the human's draws, the start, the delay).
    :param render_mode: ``human`` (a window) or ``rgb_array`` (tests).
    :param events: (tests) a callable returning the pygame events of a frame instead
        of the window's queue.
    :param person: (studies) a scripted person: a callable of the environment returning
        the pygame events of a frame, as :func:`events` does, from what the window shows
        (agents/person_sessions.py).
    :param headless: run without a window on purpose (for the ``seconds`` given);
        otherwise a missing display raises :class:`NoDisplayError`.
    :param controller: shortcut for ``config["controller"]``.
    :param world: shortcut for ``config["world"]["type"]``.
    :param shape: shortcut for ``config["contour"]["shape"]``.
    """
    if person is not None:
        events = lambda: person(env)  # noqa: E731 (env is bound below)
    if render_mode == "human" and not headless and events is None:
        problem = display_problem()
        if problem is not None:
            raise NoDisplayError(
                f"play needs a window and there is no display here ({problem}). Run it "
                "on a desktop, or on a virtual screen with `xvfb-run -s '-screen 0 "
                "1024x768x24' teleop-gym play ...`; `teleop-gym play --headless "
                "--seconds N` runs N s without a window on purpose"
            )
    if seconds is not None and not seconds > 0:
        raise ValueError(f"--seconds {seconds!r}: expected > 0")
    import gymnasium as gym

    import teleop_gym  # noqa: F401
    from teleop_gym.envs.roles import AssistantRole
    from teleop_gym.operators.base import intent_events
    from teleop_gym.operators.mouse import MouseOperator
    from teleop_gym.operators.person import attach_person, person_action
    from teleop_gym.papers.reproduce import write_csv
    from teleop_gym.scoring import env_episode_metrics

    if headless and render_mode == "human":
        os.environ["SDL_VIDEODRIVER"] = "dummy"
    settings = play_config(config, seconds, controller=controller, world=world, shape=shape)
    env = gym.make(env_id, config=settings, render_mode=render_mode).unwrapped
    act = _assistant(env, assist)
    mouse = MouseOperator(**env.config["operator"].get("mouse", {}))  # operator.mouse.*
    obs, info = env.reset(seed=int(seed))
    assisted = isinstance(env.role, AssistantRole)
    if assisted:  # the person is the human: the id's scripted human as the mind
        attach_person(env, mouse)
    else:
        mouse.reset(env.np_random, env.sim.task)
    renderer = _renderer(env)
    import pygame

    grip = Grip(renderer)

    def pointer():
        for event in events() if events is not None else pygame.event.get():
            grip.handle(event, pygame)
        return grip.cursor

    from teleop_gym.learning.datasets import EpisodeRecorder  # (Minari only to write)

    mouse.pointer = pointer
    rows, assist_off, recorder = [], True, EpisodeRecorder(env)
    while not grip.quit:
        if assisted:
            action = act(obs)
        else:  # the person is the agent: the cursor's spring as the id's action
            action = person_action(mouse, pointer(), env.sim, env.config["max_hand_force"])
        next_obs, reward, terminated, truncated, info = env.step(action)
        rows.append(env.step_rows.copy())
        recorder.step(obs, action, reward, terminated, truncated)
        obs = next_obs
        assist_off = assist_off and env.sim.gamma == 0.0
        if terminated or truncated:
            break
    env.close()
    log = np.concatenate(rows) if rows else np.zeros((0, env.sim.log_width))
    write_csv(Path(out), env.sim.columns, log)
    metrics = dict(info["metrics"])
    reason = info.get("termination_reason", "quit")
    metrics["termination_reason"] = reason
    metrics["events"] = intent_events(env.sim.operator) if assisted else []
    if env.sim.channel is not None:  # the person behind the delay: what the channel did
        metrics["channel"] = env.sim.channel_metrics()
        metrics["delay"] = float(getattr(env, "delay", env.sim.channel.delay))
    if len(log):  # the benchmark's metrics and score, by the function every episode uses
        metrics["episode_score"] = env_episode_metrics(env, log, reason, assist_off)
    if assisted and rows:
        from teleop_gym.learning.evaluation import cell_reference
        from teleop_gym.learning.references import normalised

        ref = cell_reference(env.spec.id, env)
        if ref is not None and reason != "quit":
            metrics["normalised"] = normalised(metrics["return"], ref)
    if record is not None and recorder.steps:
        from teleop_gym.learning.datasets import free_dataset_id, session_name, write_dataset

        episode = recorder.episode(obs, int(seed))
        episode.events = metrics["events"]
        name = session_name(assist if assisted else None)
        write_dataset(
            record,
            env_id,
            [episode],
            config=settings,
            dataset=free_dataset_id(Path(record), env_id, name),
            policy="person" if not assisted else f"person + {assist}",
            description=f"a person at the mouse on {env_id} (teleop-gym play)",
        )
    return metrics


def _renderer(env):
    env.render()  # opens the window (or the off-screen surface) once
    return env._renderer
