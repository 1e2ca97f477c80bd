"""``teleop-gym play``: a person drives the master with the mouse (docs/operators.md).

The person grabs the master's handle as in a haptic demo: a left button pressed over
the master panel (left) of the pygame window takes hold, and while it is held the
cursor pulls the handle through a spring
(:class:`teleop_gym.operators.mouse.MouseOperator`); letting go releases it (the
hand rests, no force). The slave panel (right) shows the world. The assistant is
off, a constant blend of the velocity field, or a trained assistant policy (an SB3
zip for AssistedContour-v2). The window shows the time, the contour error and the
return so far live; at the end the episode's log (one row per tick, the
simulator's columns) is written atomically, and the benchmark's metrics and score
(docs/scoring.md, in [0, 100]) are computed from it.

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

ENV_ID = "TeleopGym/AssistedContour-v2"  # the current assist id: its levers, the task's reward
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


def _assistant(env, assist: str):
    """The assistant's action each step: from a constant gamma or a policy file."""
    try:
        gamma = float(assist)
    except ValueError:
        from teleop_gym.operators.policy import load_model

        model = load_model(assist)
        return lambda obs: model.predict(obs, deterministic=True)[0]
    if not 0.0 <= gamma <= 1.0:
        raise ValueError(f"--assist {assist!r}: expected a gamma in [0, 1] or a policy path")
    # AssistedContour-v2's levers: the field's pull (a0 + 1) / 2 and its drive a1, both
    # at gamma; no correction force
    action = np.array([2.0 * gamma - 1.0, gamma, 0.0, 0.0], np.float32)
    return lambda obs: action


def play(
    controller: str = "mif",
    world: str = "free",
    shape: str = "circle",
    assist: str = "0",
    seconds: float = 60.0,
    out: str | Path = "play.csv",
    render_mode: str = "human",
    events=None,
    headless: bool = False,
) -> dict:
    """Run one episode with the mouse; returns the final metrics (``return``: the
    episode's summed reward; ``episode_score``: the benchmark's metrics, whose
    ``score`` is in [0, 100]).

    ``events`` (tests): a callable returning the pygame events of a frame instead of
    the window's queue. ``headless``: run without a window on purpose (for the
    ``seconds`` given); otherwise a missing display raises :class:`NoDisplayError`.
    """
    if render_mode == "human" and not headless and events is None:
        problem = display_problem()
        if problem is not None:
            raise NoDisplayError(
                f"play needs a window and there is no display here ({problem}). Run it "
                "on a desktop, or on a virtual screen with `xvfb-run -s '-screen 0 "
                "1024x768x24' teleop-gym play ...`; `teleop-gym play --headless "
                "--seconds N` runs N s without a window on purpose"
            )
    if not seconds > 0:
        raise ValueError(f"--seconds {seconds!r}: expected > 0")
    import gymnasium as gym

    import teleop_gym  # noqa: F401
    from teleop_gym.papers.reproduce import write_csv
    from teleop_gym.scoring import env_episode_metrics

    if headless and render_mode == "human":
        os.environ["SDL_VIDEODRIVER"] = "dummy"
    env = gym.make(
        ENV_ID,
        config={
            "controller": controller,
            "world": {"type": world},
            "contour": {"shape": shape},
            "operator": {"type": "mouse"},
            "human_presets": [],  # the person is the operator
            "episode_length": float(seconds),
            "randomize": {"enabled": False},
        },
        render_mode=render_mode,
    ).unwrapped
    act = _assistant(env, assist)
    obs, info = env.reset(seed=0)
    renderer = _renderer(env)
    import pygame

    grip = Grip(renderer)

    def pointer():
        for event in events() if events is not None else pygame.event.get():
            grip.handle(event, pygame)
        return grip.cursor

    env.sim.operator.pointer = pointer
    rows, assist_off = [], True
    while not grip.quit:
        obs, reward, terminated, truncated, info = env.step(act(obs))
        rows.append(env.step_rows.copy())
        assist_off = assist_off and env.sim.gamma == 0.0
        if terminated or truncated:
            break
    env.close()
    log = np.concatenate(rows) if rows else np.zeros((0, env.sim.log_width))
    write_csv(Path(out), env.sim.columns, log)
    metrics = dict(info["metrics"])
    reason = info.get("termination_reason", "quit")
    metrics["termination_reason"] = reason
    if len(log):  # the benchmark's metrics and score, by the function every episode uses
        metrics["episode_score"] = env_episode_metrics(env, log, reason, assist_off)
    return metrics


def _renderer(env):
    env.render()  # opens the window (or the off-screen surface) once
    return env._renderer
