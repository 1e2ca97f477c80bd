"""Writing a reproduction's files: atomically (a temporary file in the same folder, then a
rename), JSON with numpy values made plain, and whether figures can be drawn."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np


def write_atomic(path: Path, text: str) -> None:
    handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    os.chmod(tmp, 0o644)  # mkstemp makes it private; results are for everyone
    try:
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_csv(path: Path, header, rows: np.ndarray) -> None:
    lines = [",".join(header)]
    lines += [",".join(f"{v:.10g}" for v in row) for row in rows]
    write_atomic(path, "\n".join(lines) + "\n")


def jsonable(value):
    """``value`` with numpy scalars and arrays as Python ones, non-finite floats as None."""
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return None if not np.isfinite(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def write_json(path: Path, data: dict) -> None:
    write_atomic(path, json.dumps(jsonable(data), indent=2) + "\n")


FIGURES_NEED = "figures need matplotlib: pip install 'teleop_gym[plot]'"


def figures_possible() -> bool:
    """Whether matplotlib is installed (the ``plot`` extra): without it a reproduction
    writes its metrics and CSVs and skips its figures, saying so."""
    import importlib.util

    return importlib.util.find_spec("matplotlib") is not None
