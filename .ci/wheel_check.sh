#!/usr/bin/env bash
# The installed package, not the checkout: build the wheel, install it into a fresh
# virtualenv, and from a folder outside the checkout make every registered id and
# reproduce a paper run (the configs must have shipped inside the wheel).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
pip wheel --no-deps --no-build-isolation -w "$work/dist" "$repo" >/dev/null
python -m venv "$work/venv"
"$work/venv/bin/pip" install -q "$work"/dist/teleop_gym-*.whl "matplotlib>=3.8"
cd "$work"
XDG_CACHE_HOME="$work/cache" "$work/venv/bin/python" - <<'PY'
import gymnasium as gym
import numpy as np
import teleop_gym

assert "site-packages" in teleop_gym.__file__, teleop_gym.__file__
for env_id in teleop_gym.ENV_IDS:
    env = gym.make(env_id)
    env.reset(seed=0)
    obs, *_ = env.step(np.zeros(env.action_space.shape, np.float32))
    assert np.all(np.isfinite(obs)), env_id
    print(f"wheel: {env_id} ok")
PY
XDG_CACHE_HOME="$work/cache" "$work/venv/bin/teleop-gym" reproduce mif --out "$work/out"
test -s "$work/out/mif/metrics.json"
echo "wheel check: 1 passed, 0 failed"
