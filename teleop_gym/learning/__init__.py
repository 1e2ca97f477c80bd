"""Learned policies with stable-baselines3 (torch and SB3 imported lazily).

- ``training``: ``teleop-gym train`` (checkpoints, resume, model cards);
- ``evaluation``: ``teleop-gym evaluate``, the baselines, 95% confidence intervals;
- ``models``: an env by id, a model and its card (what both of them load);
- ``sb3vec``: the native vector env as an SB3 ``VecEnv``.

May import: core, model, controllers, world, channel, operators, simulation, envs, scoring.
"""
