"""A vector environment's info dicts (docs/architecture.md): the copies' infos stacked as
Gymnasium's ``VectorEnv`` stacks them, and back (the native vector env and its batched
assist step both build them).

:func:`stack_infos` and :func:`unstack_infos` are re-exported by
:mod:`teleop_gym.envs.vector`."""

from __future__ import annotations

import numpy as np


def stack_infos(infos: list[dict], n: int) -> dict:
    """The vector info of ``n`` environments' infos, as Gymnasium's
    ``VectorEnv._add_info`` builds it one environment at a time (every key paired with
    its ``_key`` mask; an array's type from the first environment that has the key),
    built once per key instead of once per key and environment (and without looking
    for the environments that have a key where every info has the same keys)."""
    keys = infos[0].keys() if infos else ()
    alike = len(infos) == n and all(info.keys() == keys for info in infos)
    out: dict = {}
    for key in keys if alike else dict.fromkeys(k for info in infos for k in info):
        have = range(n) if alike else [i for i, info in enumerate(infos) if key in info]
        values = [infos[i][key] for i in have]
        first = values[0]
        if isinstance(first, dict) and key != "final_obs":
            array = stack_infos([info.get(key, {}) for info in infos], n)
        else:
            if key != "final_obs" and (
                type(first) in (int, float, bool) or issubclass(type(first), np.number)
            ):
                array = np.zeros(n, dtype=type(first))
            elif key != "final_obs" and isinstance(first, np.ndarray):
                array = np.zeros((n, *first.shape), dtype=first.dtype)
            else:
                array = np.full(n, fill_value=None, dtype=object)
            for i, value in zip(have, values, strict=True):
                array[i] = value
        mask = np.zeros(n, dtype=np.bool_)
        mask[list(have)] = True
        out[key], out[f"_{key}"] = array, mask
    return out


def unstack_infos(info: dict, n: int) -> list[dict]:
    """The inverse of :func:`stack_infos`: each environment's own info dict (the keys
    its mask marks, nested dicts unstacked too), for APIs that want a list (SB3)."""
    out: list[dict] = [{} for _ in range(n)]
    for key, value in info.items():
        if key.startswith("_") and key[1:] in info:
            continue
        mask = info.get(f"_{key}")
        parts = unstack_infos(value, n) if isinstance(value, dict) else value
        for i in range(n):
            if mask is None or mask[i]:
                out[i][key] = parts[i]
    return out
