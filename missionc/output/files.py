"""Reading files as data: regular files only, within a size limit, inside a folder.

Input: a path (or a folder and a relative path in it). Output: the bytes of a regular file,
or an `UnsafeFile` error saying why it was not read: not a regular file (a FIFO would block
forever, /dev/zero never ends), larger than the limit, a symbolic link on the way, or a path
that leaves the folder. `entries(root)` lists everything under a folder without following
symbolic links. Nothing here trusts a path it was given to stay where it says.
"""

from __future__ import annotations

import enum
import errno
import os
import posixpath
import stat
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

MAX_BUILD_FILE_BYTES = 1 << 30
"""The largest file of a build folder read back (1 GiB: the state of a day of flights of
a large fleet is tens of MB)."""


class UnsafeFile(Exception):
    """A file that is not read: `reason` says why, in words for a diagnostic."""

    def __init__(self, path: str, reason: str) -> None:
        self.path, self.reason = path, reason
        super().__init__(f"{path}: {reason}")


class Kind(enum.Enum):
    FILE = "file"
    FOLDER = "folder"
    SYMLINK = "symbolic link"
    OTHER = "special file"


def _kind(mode: int) -> Kind:
    if stat.S_ISLNK(mode):
        return Kind.SYMLINK
    if stat.S_ISREG(mode):
        return Kind.FILE
    if stat.S_ISDIR(mode):
        return Kind.FOLDER
    return Kind.OTHER


_SPECIAL = {
    stat.S_ISDIR: "a folder",
    stat.S_ISFIFO: "a named pipe (FIFO)",
    stat.S_ISCHR: "a character device",
    stat.S_ISBLK: "a block device",
    stat.S_ISSOCK: "a socket",
}


def _what(mode: int) -> str:
    return next((text for test, text in _SPECIAL.items() if test(mode)), "not a regular file")


def _read_fd(fd: int, path: str, limit: int) -> bytes:
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        raise UnsafeFile(path, f"it is {_what(info.st_mode)}, not a regular file")
    chunks: list[bytes] = []
    total = 0
    while True:  # st_size is not trusted: files in /proc say 0 and still have bytes
        chunk = os.read(fd, min(1 << 20, limit + 1 - total))
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)
        total += len(chunk)
        if total > limit:
            raise UnsafeFile(path, f"it is larger than {limit:,} bytes")


def read_regular(path: str | Path, limit: int, *, follow: bool = True) -> bytes:
    """The bytes of the regular file at `path`: UnsafeFile when it is anything else (opened
    without blocking, so a FIFO is refused, not waited on) or longer than `limit` bytes;
    OSError when it cannot be opened. With `follow=False` a symbolic link is refused too."""
    flags = os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC
    if not follow:
        flags |= os.O_NOFOLLOW
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        if not follow and exc.errno == errno.ELOOP:  # the last component is a link
            raise UnsafeFile(str(path), "it is a symbolic link") from None
        raise
    try:
        return _read_fd(fd, str(path), limit)
    finally:
        os.close(fd)


def inside(rel: str) -> str | None:
    """`rel` normalised (POSIX), or None when it is absolute, empty or leaves its folder."""
    if not isinstance(rel, str) or not rel or "\x00" in rel or "\\" in rel:
        return None
    norm = posixpath.normpath(rel)
    if norm.startswith("/") or norm == "." or norm == ".." or norm.startswith("../"):
        return None
    return norm


def read_inside(root: str | Path, rel: str, limit: int) -> bytes:
    """The bytes of the regular file `rel` inside folder `root`: UnsafeFile when `rel` leaves
    the folder, passes through a symbolic link (any component), or is not a regular file."""
    norm = inside(rel)
    if norm is None:
        raise UnsafeFile(str(rel), "the path is not inside the build folder")
    here = Path(root)
    parts = norm.split("/")
    for part in parts[:-1]:
        here = here / part
        mode = os.lstat(here).st_mode
        if not stat.S_ISDIR(mode):
            raise UnsafeFile(norm, f"`{part}` on its way is {_kind(mode).value}, not a folder")
    return read_regular(here / parts[-1], limit, follow=False)


@dataclass(frozen=True, slots=True)
class Entry:
    """One thing under a folder: its path relative to the folder (POSIX) and its kind."""

    rel: str
    kind: Kind


def entries(root: str | Path) -> Iterator[Entry]:
    """Everything under `root`, sorted per folder, without following symbolic links (a
    link is listed, never entered). OSError when a folder cannot be listed."""
    stack = [""]
    while stack:
        prefix = stack.pop()
        with os.scandir(Path(root) / prefix if prefix else root) as it:
            found = sorted(it, key=lambda e: e.name)
        subfolders = []
        for e in found:
            rel = f"{prefix}/{e.name}" if prefix else e.name
            kind = _kind(e.stat(follow_symlinks=False).st_mode)
            yield Entry(rel, kind)
            if kind is Kind.FOLDER:
                subfolders.append(rel)
        stack.extend(reversed(subfolders))
