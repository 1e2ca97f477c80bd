import os

import numpy as np
import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


# hypothesis: a bounded run in CI; `python -m pytest tests/test_properties.py
# --hypothesis-profile long` for a long search
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", max_examples=30, deadline=None)
settings.register_profile("long", max_examples=3000, deadline=None)
settings.load_profile("ci")
