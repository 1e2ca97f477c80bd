"""One writer per results folder: ``bench`` and ``train`` hold a lock on ``.lock`` in
their output folder while they run.

The lock is an advisory ``flock`` on the file, which the operating system releases
when the process ends however it ends (a kill included), so a killed run never
leaves a stale lock: its file stays, and the next run takes the lock over. A run
that ends, or fails, removes the file (and the folder it made, where it wrote
nothing). The file holds the holder's process id and start time, for the message a
second run gets.
Where ``fcntl`` is missing (Windows) the lock is a no-op.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from teleop_gym.core.config import ConfigError

try:
    import fcntl
except ImportError:  # pragma: no cover (Windows)
    fcntl = None

LOCK_NAME = ".lock"


class FolderLock:
    """``with FolderLock(folder, "bench"):`` -- refuses with a ``ConfigError`` while
    another process holds the folder."""

    def __init__(self, folder: str | Path, what: str):
        self.path = Path(folder) / LOCK_NAME
        self.what = what
        self.handle = None
        self.made_folder = False

    def __enter__(self) -> FolderLock:
        if fcntl is None:
            return self
        self.made_folder = not self.path.parent.exists()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        while True:
            handle = open(self.path, "a+")
            try:
                fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                handle.seek(0)
                holder = handle.read().strip() or "another process"
                handle.close()
                raise ConfigError(
                    f"{self.path.parent} is in use by {holder}: one {self.what} at a time "
                    "writes into a folder. Wait for it to end (or stop it) and run this again "
                    "(it resumes), or choose another --out"
                ) from None
            # the holder before us removes the file as it lets go: a lock on that file
            # is no lock, so take the one at the path now
            try:
                same = os.stat(self.path).st_ino == os.fstat(handle.fileno()).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            handle.close()
        handle.seek(0)
        handle.truncate()
        started = time.strftime("%Y-%m-%d %H:%M:%S")
        handle.write(f"teleop-gym {self.what} (process {os.getpid()}, since {started})\n")
        handle.flush()
        self.handle = handle
        return self

    def __exit__(self, *exc) -> None:
        """Lets go and removes the file (and the folder, if this lock made it and the
        run wrote nothing into it): a run that ends, or fails, leaves no trace of it."""
        if self.handle is not None:
            self.path.unlink(missing_ok=True)  # while held: no one waits on this file
            fcntl.flock(self.handle.fileno(), fcntl.LOCK_UN)
            self.handle.close()
            self.handle = None
            if self.made_folder:
                try:
                    self.path.parent.rmdir()  # only if empty
                except OSError:
                    pass
