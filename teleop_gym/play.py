"""``teleop-gym play``: a person drives the master with the mouse (docs/operators.md).

The cursor over the master panel (left) of the pygame window pulls the master's
handle through a spring (:class:`teleop_gym.operators.mouse.MouseOperator`); the
slave panel (right) shows the world. The assistant is off, a constant blend of the
velocity field, or a trained assistant policy (an SB3 zip for AssistedContour).
The window shows the time, the contour error and the score live; at the end the
episode's log (one row per tick, the simulator's columns) is written atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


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
    action = np.array([2.0 * gamma - 1.0, 0.0, 0.0], np.float32)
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
) -> dict:
    """Run one episode with the mouse; returns the final metrics.

    ``events`` (tests): a callable returning the pygame events of a frame instead of
    the window's queue.
    """
    import gymnasium as gym

    import teleop_gym  # noqa: F401
    from teleop_gym.reproduce import write_csv
    from teleop_gym.scoring import env_episode_metrics

    env = gym.make(
        "TeleopGym/AssistedContour-v1",
        config={
            "controller": controller,
            "world": {"type": world},
            "contour": {"shape": shape},
            "operator": {"type": "mouse"},
            "episode_length": float(seconds),
            "randomize": {"enabled": False},
        },
        render_mode=render_mode,
    ).unwrapped
    act = _assistant(env, assist)
    obs, info = env.reset(seed=0)
    renderer = _renderer(env)
    import pygame

    state = {"cursor": None, "quit": False}

    def pointer():
        for event in events() if events is not None else pygame.event.get():
            if event.type == pygame.QUIT:
                state["quit"] = True
            elif event.type == pygame.MOUSEMOTION:
                state["cursor"] = renderer.to_world(event.pos)
        return state["cursor"]

    env.sim.operator.pointer = pointer
    rows, assist_off = [], True
    while not state["quit"]:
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
