"""Writing the learners' files atomically: a reader (or a resumed run) sees the old
file or the new one, never half of one; and whether a model zip is whole."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path


def write_atomically(path: Path, write) -> None:
    """``write(tmp_path)`` then rename onto ``path``: a reader sees the old or the new file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    os.close(handle)
    try:
        write(tmp)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_json_atomically(path: Path, data: dict) -> None:
    def write(tmp):
        with open(tmp, "w") as f:
            json.dump(data, f, indent=1, default=_jsonable)

    write_atomically(path, write)


def save_model_atomically(model, path: Path) -> None:
    def write(tmp):
        model.save(tmp)
        if os.path.exists(tmp + ".zip"):  # SB3 appends .zip to a name without it
            os.replace(tmp + ".zip", tmp)

    write_atomically(path, write)


def append_line(path: Path, data: dict) -> None:
    """One JSON line appended and flushed to disk."""
    with open(path, "a") as f:
        f.write(json.dumps(data, default=_jsonable) + "\n")
        f.flush()
        os.fsync(f.fileno())


def _jsonable(value):
    import numpy as np

    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def whole_model_zip(path: Path) -> bool:
    """Whether ``path`` is a whole stable-baselines3 zip: SB3's members there and every
    CRC right. (A model cut short can still open as a zip: the policy's own torch zip is
    stored inside it, and a cut past it finds that one's directory.)"""
    import zipfile

    try:
        with zipfile.ZipFile(path) as archive:
            members = set(archive.namelist())
            return {"data", "policy.pth"} <= members and archive.testzip() is None
    except (zipfile.BadZipFile, OSError, EOFError):
        return False
