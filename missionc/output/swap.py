"""Putting a finished folder in place in one step: the old one or the new one is always there.

Input: a finished folder `new` and the place `target` next to it. Output: `new`'s content at
`target`; the previous content (if any) at `new`'s old name, for the caller to remove.

On Linux (3.15 and later, on the file systems that support it: ext4, xfs, btrfs, tmpfs...)
`renameat2(RENAME_EXCHANGE)` swaps the two names atomically: a process killed at any moment
leaves either the previous build or the new one at `target`, never nothing. Elsewhere, or
where the file system refuses the exchange, the fallback is two renames (the old folder
aside, the new one in), with the old one's name recorded so that `recover` puts it back if
the process dies between them; `exchange` says which of the two it used.
"""

from __future__ import annotations

import ctypes
import errno
import os
import sys
from collections.abc import Callable
from pathlib import Path

RENAME_NOREPLACE = 1
RENAME_EXCHANGE = 2

_AT_FDCWD = -100


def _renameat2() -> object | None:
    """libc's `renameat2`, or None where there is none (not Linux, old glibc)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    return fn


_RENAMEAT2 = _renameat2()


class Unsupported(Exception):
    """The system or the file system cannot exchange two names atomically."""


def renameat2(src: Path, dst: Path, flags: int) -> None:
    """`renameat2(2)` on two paths: OSError as the system reports it; Unsupported when the
    call or the flag does not exist here."""
    if _RENAMEAT2 is None:
        raise Unsupported("renameat2 is not available")
    rc = _RENAMEAT2(_AT_FDCWD, os.fsencode(src), _AT_FDCWD, os.fsencode(dst), flags)  # type: ignore[operator]
    if rc != 0:
        err = ctypes.get_errno()
        if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
            raise Unsupported(os.strerror(err))
        raise OSError(err, os.strerror(err), str(src), None, str(dst))


def exchange(
    new: Path,
    target: Path,
    aside: Path,
    *,
    atomic: bool = True,
    step: Callable[[str], None] = lambda _name: None,
) -> str:
    """Put folder `new` at `target`; the previous folder at `target` (if any) ends up at
    `new` (atomic exchange) or at `aside` (fallback, `step("aside")` between its two
    renames). Returns "exchange", "rename" (there was nothing at `target`) or "fallback"."""
    if not os.path.lexists(target):
        try:
            renameat2(new, target, RENAME_NOREPLACE)
        except Unsupported:
            os.rename(new, target)
        return "rename"
    if atomic:
        try:
            renameat2(new, target, RENAME_EXCHANGE)
            return "exchange"
        except Unsupported:
            pass
    os.rename(target, aside)
    step("aside")
    os.rename(new, target)
    return "fallback"


def recover(target: Path, aside: Path) -> bool:
    """After a fallback swap died between its two renames (`target` missing, the previous
    folder at `aside`): put the previous folder back. True when it did."""
    if os.path.lexists(target) or not aside.is_dir():
        return False
    os.rename(aside, target)
    return True
