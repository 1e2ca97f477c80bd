"""Timings printed by ``teleop-gym perf loop|envs|worlds``: the loop, the environments, the worlds.

Timings use pre-drawn actions (a gymnasium ``Box.sample()`` costs about as much
as a cheap step) and exclude compilation (one warm-up call first).
"""

from __future__ import annotations

import time

import numpy as np

CONTROLLERS = ("mif", "umif", "spsd")


def loop_speed(controllers=CONTROLLERS, ticks: int = 20000, repeat: int = 3) -> dict:
    """Ticks per second of the bare compiled loop, in free space on the contour."""
    from teleop_gym.build import build

    rows = {}
    for controller in controllers:
        config = {
            "controller": controller,
            "target_system": {"start": "aligned", "damping": 2.0},
            "initial": {"slave_q": [np.pi / 3, np.pi / 2]},
            "gains": {"umif": {"target_input": "estimated_forces"}},
        }
        sim = build(config, warn=False)
        log = sim.new_log(ticks)
        sim.advance(min(10, ticks), log)  # compile and warm up
        best = float("inf")
        for _ in range(repeat):
            sim.reset()
            started = time.perf_counter()
            done = sim.advance(ticks, log)
            best = min(best, (time.perf_counter() - started) / max(done, 1))
        rows[controller] = {
            "ticks_per_second": 1.0 / best,
            "us_per_tick": best * 1e6,
            "realtime_factor": sim.dt / best,
        }
    return rows


def env_speed(env_ids=None, controllers=CONTROLLERS, steps: int = 2000) -> dict:
    """Environment steps per second with random pre-drawn actions."""
    import gymnasium as gym

    import teleop_gym

    rows = {}
    for env_id in env_ids or teleop_gym.ENV_IDS:
        for controller in controllers:
            env = gym.make(env_id, config={"controller": controller})
            rng = np.random.default_rng(0)
            actions = rng.uniform(-0.3, 0.3, (steps, env.action_space.shape[0]))
            actions = actions.astype(np.float32)
            env.reset(seed=0)
            env.step(actions[0])
            started = time.perf_counter()
            for a in actions:
                _, _, terminated, truncated, _ = env.step(a)
                if terminated or truncated:
                    env.reset()
            elapsed = time.perf_counter() - started
            rows[f"{env_id}[{controller}]"] = {"steps_per_second": steps / elapsed}
    return rows


WORLD_PUSH = {  # scene -> the hand's direction of push from the top of the circle
    "wall": (0.0, 1.0),  # into the wall
    "groove": (0.0, 1.0),  # into the outer wall
    "obstacles": (-0.88, -0.47),  # toward the disc at 135 degrees (inside the circle)
    "puck": (-0.986, -0.165),  # toward the puck at 1.9 rad, then pushing it
}


def world_costs(seconds: float = 6.0, force: float = 5.0) -> dict:
    """Per scene: cost per tick, force ripple and penetration while pushing (MIF)."""
    import gymnasium as gym

    import teleop_gym  # noqa: F401

    rows = {}
    for world in ("free", "paper_spring", *WORLD_PUSH):
        env = gym.make(
            "TeleopGym/ContourFollowing-v2",
            config={
                "world": {"type": world},
                "termination": {"max_contour_error": 2.0},
                "randomize": {"enabled": False},  # push from the top of the circle
            },
        ).unwrapped
        env.reset(seed=0)
        direction = np.asarray(WORLD_PUSH.get(world, (0.0, 0.0)))
        action = direction * force / env.config["max_hand_force"]
        steps = int(seconds / env.config["dt_agent"])
        magnitudes = []
        started = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, _, info = env.step(action)
            magnitudes.append(np.linalg.norm(info["F_E"]))
            if terminated:
                break
        elapsed = time.perf_counter() - started
        late = np.array(magnitudes[len(magnitudes) // 2 :])
        row = {
            "us_per_tick": elapsed / (len(magnitudes) * env.ticks_per_step) * 1e6,
            "mean_F_E_N": float(late.mean()),
            "ripple_pp_N": float(np.ptp(late)),
        }
        if not env.world.static:
            row["max_penetration_m"] = env.world.max_penetration
        rows[world] = row
    return rows


def print_rows(title: str, rows: dict) -> None:
    print(title)
    for name, row in rows.items():
        values = "  ".join(f"{k} = {v:,.4g}" for k, v in row.items())
        print(f"  {name:48s} {values}")
