#!/usr/bin/env bash
# The installed package, not the checkout: build the wheel, install it into a fresh
# virtualenv, and from a folder outside the checkout make every registered id and
# reproduce a paper run (the configs must have shipped inside the wheel).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
pip wheel --no-deps -q -w "$work/dist" "$repo"  # an isolated build: setuptools from the registry
python -m venv "$work/venv"
# without the plot extra first: a reproduction must still write its metrics
"$work/venv/bin/pip" install -q "$work"/dist/teleop_gym-*.whl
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
"$work/venv/bin/teleop-gym" --version
if "$work/venv/bin/python" -c "import matplotlib" 2>/dev/null; then
    echo "wheel: matplotlib came with the wheel alone" >&2; exit 1
fi
XDG_CACHE_HOME="$work/cache" "$work/venv/bin/teleop-gym" reproduce mif --out "$work/bare" 2>"$work/bare.err"
cat "$work/bare.err"
test -s "$work/bare/mif/metrics.json"
grep -q "pip install 'teleop_gym\[plot\]'" "$work/bare.err"
if ls "$work"/bare/mif/*.png >/dev/null 2>&1; then
    echo "wheel: figures drawn without matplotlib?" >&2; exit 1
fi
echo "wheel: reproduce mif without matplotlib: metrics written, figures skipped with the hint"
# then with the plot extra: the figures
"$work/venv/bin/pip" install -q "matplotlib>=3.8"
XDG_CACHE_HOME="$work/cache" "$work/venv/bin/teleop-gym" reproduce mif --out "$work/out"
test -s "$work/out/mif/metrics.json"
ls "$work"/out/mif/*.png >/dev/null
echo "wheel check: 2 passed, 0 failed"
