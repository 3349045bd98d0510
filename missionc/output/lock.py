"""One writer at a time per build folder: an advisory lock on a file next to it.

Input: the folder `DIR/<mission>` about to be written (or replanned into). Output: a context
in which no other missionc process writes it; others wait their turn (up to `timeout`
seconds, then `LockTimeout`). The lock is `flock(2)` on `DIR/.<mission>.lock`: the kernel
releases it when its holder exits, killed or not, so a crashed build never leaves it held.
The lock file itself stays (removing it would race with the next process opening it).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import time
from collections.abc import Iterator
from pathlib import Path

DEFAULT_TIMEOUT = 900.0
"""s a build waits for another build of the same mission (a long build takes minutes)."""

_POLL = 0.05


class LockTimeout(Exception):
    """Another process held the lock of `path` for longer than the timeout."""

    def __init__(self, path: Path, timeout: float) -> None:
        self.path, self.timeout = path, timeout
        super().__init__(f"{path} is locked")


def lock_path(folder: Path) -> Path:
    """The lock file of build folder `folder`: `.<name>.lock` beside it."""
    return folder.with_name(f".{folder.name}.lock")


@contextlib.contextmanager
def folder_lock(folder: Path, timeout: float = DEFAULT_TIMEOUT) -> Iterator[None]:
    """Hold the lock of `folder` (see the module docstring); OSError when the lock file
    cannot be created (a read-only or missing parent)."""
    path = lock_path(folder)
    fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
    try:
        deadline = time.monotonic() + timeout
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() >= deadline:
                    raise LockTimeout(path, timeout) from None
                time.sleep(_POLL)
        yield
    finally:
        os.close(fd)  # closing the descriptor releases the lock
