import os

import numpy as np
import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


@pytest.hookimpl(trylast=True)
def pytest_configure(config):
    """With xdist's workers (the README's ``-n auto``): compile every kernel first, in
    one process per core, so that no two workers compile the same kernel (a cold
    cache costs about 145 s on 2 cores, measured by .ci/run on 2026-12-24). A plain run compiles
    lazily as before; TELEOP_GYM_WARMUP=1 / 0 forces it on / off."""
    import numba

    if hasattr(config, "workerinput") or numba.config.DISABLE_JIT:
        return
    wanted = os.environ.get("TELEOP_GYM_WARMUP")
    workers = (
        config.getoption("numprocesses", None) if config.pluginmanager.has_plugin("xdist") else None
    )
    if wanted == "0" or (wanted != "1" and not workers):
        return
    from teleop_gym.app.warmup import compile_all
    from teleop_gym.core.jit import compiled_all

    if compiled_all():
        return
    reporter = config.pluginmanager.get_plugin("terminalreporter")
    say = reporter.write_line if reporter is not None else print
    compile_all(log=lambda text: say(f"teleop_gym: {text}"))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


# hypothesis: a bounded run in CI, derandomized so that the same commit draws the same
# examples (a CI verdict is not a lottery); `python -m pytest tests/test_properties.py
# --hypothesis-profile long` for a long randomized search
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", max_examples=30, deadline=None, derandomize=True)
settings.register_profile("long", max_examples=3000, deadline=None)
settings.load_profile("ci")
