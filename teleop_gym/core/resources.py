"""Where the configuration files that ship with the package live.

The top-level ``configs/`` folder of the source tree is installed as the
``teleop_gym.configs`` package (see pyproject.toml), so the same files are found
from an editable install and from a wheel; a bare source checkout on the path
finds ``configs/`` beside the package.
"""

from __future__ import annotations

from pathlib import Path


def config_dir() -> Path:
    """The folder holding ``paper/``, ``worlds/``, ``envs/`` (and the other configs)."""
    try:
        import teleop_gym.configs as package
    except ImportError:
        return Path(__file__).resolve().parents[2] / "configs"  # teleop_gym/core/ -> the tree
    return Path(next(iter(package.__path__)))


def config_names(kind: str) -> list[str]:
    """The names (file stems) of the YAML files of ``configs/<kind>/``."""
    return sorted(p.stem for p in (config_dir() / kind).glob("*.yaml"))
