"""Writing a build folder so that a build is never lost: `DIR/<mission>/` holds the previous
build or the new one at every moment.

Input: artefact bytes by relative path, and the folder `target` to hold exactly them.
Output: the folder, or MissionError with one MC5xx diagnostic naming the path:
MC504 something that is not a build folder is in the way (a file, a symbolic link, a folder
missionc did not write), MC505 the system refused (read-only file system, full disk,
permissions), MC506 another build of the mission held the lock for too long.

Steps, under the mission folder's lock (`output.lock`): put back a previous build a fallback
swap left aside; remove the temporary folders of killed builds; write every file into a new
temporary sibling `.<mission>.XXXXXXXX.tmp` (modes from the user's umask, each file synced);
swap it with `target` in one step (`output.swap`); remove the previous build. A process killed
anywhere leaves `target` as it was or complete, and the next build cleans up after it.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path

from missionc.diagnostics import Diagnostic, MissionError
from missionc.output.files import inside
from missionc.output.lock import DEFAULT_TIMEOUT, LockTimeout, folder_lock
from missionc.output.swap import exchange, recover

Step = Callable[[str], None]
"""Called with the name of each step as it is reached: "created" (the temporary folder),
"written" (every file in it), "aside" (fallback only: the previous build moved aside),
"swapped", "cleaned"."""

_HINTS = {
    errno.EROFS: "the file system is read-only: build into a writable folder (`-o DIR`)",
    errno.ENOSPC: "the disk is full: free some space, or build elsewhere (`-o DIR`)",
    errno.EDQUOT: "the disk quota is used up: free some space, or build elsewhere (`-o DIR`)",
    errno.EACCES: "missionc may not write there: check the folder's permissions, or build "
    "elsewhere (`-o DIR`)",
    errno.EPERM: "missionc may not write there: check the folder's permissions, or build "
    "elsewhere (`-o DIR`)",
    errno.ENAMETOOLONG: "a path is too long for the file system: use a shorter output folder",
    errno.ENOTDIR: "a file stands where a folder of the path should be: choose another `-o DIR`",
}


def os_problem(exc: OSError, path: Path | str, doing: str = "write") -> MissionError:
    """MC505 for an OSError met while `doing` (write, read) `path` (or the path the system
    names)."""
    where = exc.filename if exc.filename else path
    hint = _HINTS.get(exc.errno or 0, "check the output folder (`-o DIR`) and the disk")
    return MissionError(
        [Diagnostic("MC505", f"cannot {doing} `{where}`: {exc.strerror or exc}", None, hint)]
    )


def _in_the_way(target: Path, message: str) -> MissionError:
    return MissionError(
        [
            Diagnostic(
                "MC504",
                f"`{target}` {message}; missionc does not replace it",
                None,
                "move it away, or build into another folder (`-o DIR`)",
            )
        ]
    )


def _check_target(target: Path) -> None:
    """MC504 unless `target` is absent, an empty folder or a folder missionc wrote."""
    if target.is_symlink():
        raise _in_the_way(target, "is a symbolic link")
    if not target.exists():
        return
    if not target.is_dir():
        raise _in_the_way(target, "is a file, not a build folder")
    if any(target.iterdir()) and not (target / "manifest.json").is_file():
        raise _in_the_way(target, "is a folder missionc did not write (it has no manifest.json)")


def _aside(target: Path) -> Path:
    return target.with_name(f".{target.name}.old")


def _clean_stale(target: Path) -> None:
    """Remove what killed writes of `target` left: temporary folders and a previous build
    put aside (after `recover` had its chance to put it back)."""
    pattern = re.compile(rf"\.{re.escape(target.name)}\.[A-Za-z0-9_]+\.tmp")
    for entry in os.scandir(target.parent):
        if pattern.fullmatch(entry.name) and entry.is_dir(follow_symlinks=False):
            shutil.rmtree(entry.path)
    aside = _aside(target)
    if aside.is_dir() and not aside.is_symlink() and target.is_dir():
        shutil.rmtree(aside)


def user_umask() -> int:
    """The process's umask (read without changing it where /proc says it)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _write_file(path: Path, data: bytes) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
        os.fsync(fd)
    finally:
        os.close(fd)


def _sync_folder(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fill(tmp: Path, files: Mapping[str, bytes]) -> None:
    """Write every file under `tmp`, each synced, then the folders."""
    folders = {tmp}
    for rel, data in sorted(files.items()):
        path = tmp / rel
        for parent in reversed(path.relative_to(tmp).parents[:-1]):
            if tmp / parent not in folders:
                (tmp / parent).mkdir()
                folders.add(tmp / parent)
        _write_file(path, data)
    for folder in sorted(folders, key=lambda p: len(p.parts), reverse=True):
        _sync_folder(folder)


def _check_paths(files: Mapping[str, bytes]) -> None:
    for rel in files:
        if inside(rel) != rel:
            raise ValueError(f"artefact path escapes the output folder: {rel}")


def _swap_in(target: Path, files: Mapping[str, bytes], step: Step, atomic: bool) -> None:
    """The steps of the module docstring, the lock held."""
    target.parent.mkdir(parents=True, exist_ok=True)
    _check_target(target)
    aside = _aside(target)
    recover(target, aside)
    _clean_stale(target)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        os.chmod(tmp, 0o777 & ~user_umask())
        step("created")
        _fill(tmp, files)
        step("written")
        how = exchange(tmp, target, aside, atomic=atomic, step=step)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    step("swapped")
    _sync_folder(target.parent)
    shutil.rmtree(tmp if how == "exchange" else aside, ignore_errors=True)
    step("cleaned")


@contextlib.contextmanager
def mission_lock(folder: Path, timeout: float = DEFAULT_TIMEOUT) -> Iterator[None]:
    """Hold the lock of build folder `folder` (`output.lock`): MC506 when another process
    holds it for longer than `timeout` s, MC505 when the lock file cannot be made."""
    held = contextlib.ExitStack()
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        held.enter_context(folder_lock(folder, timeout))
    except LockTimeout as exc:
        raise MissionError(
            [
                Diagnostic(
                    "MC506",
                    f"another missionc process has been writing `{folder}` for more than "
                    f"{exc.timeout:g} s (it holds `{exc.path}`)",
                    None,
                    "wait for the other build to finish, or stop it",
                )
            ]
        ) from None
    except OSError as exc:
        raise os_problem(exc, folder) from None
    with held:  # errors of the caller's body are the caller's, not the lock's
        yield


def write_atomically(
    target: Path,
    files: Mapping[str, bytes],
    *,
    locked: bool = False,
    lock_timeout: float = DEFAULT_TIMEOUT,
    step: Step = lambda _name: None,
    atomic: bool = True,
) -> None:
    """Replace folder `target` by one holding exactly `files` (see the module docstring).
    `locked`: the caller holds the lock (`mission_lock`) of the build folder `target` is in.
    `atomic=False` uses the two-rename fallback (for its tests)."""
    target = Path(target)
    _check_paths(files)
    with contextlib.nullcontext() if locked else mission_lock(target, lock_timeout):
        try:
            _swap_in(target, files, step, atomic)
        except OSError as exc:
            raise os_problem(exc, target) from None
