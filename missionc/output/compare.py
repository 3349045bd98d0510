"""`build --check`: every file and folder under a build folder against the files of a build.

Input: the folder on disk, the files it should hold (relative path → bytes) and a verifier for
the replans `missionc replan` wrote into it later (folders `…/replan/<event>/` the build does
not make: the build cannot know their bytes, their own manifest records them). Output: one
line per difference, empty when the folder is exactly the build:

    missing  REL      a file of the build is not on disk
    changed  REL      its bytes differ
    extra    REL      a file (or `REL/`, a folder) the build does not make
    symlink  REL      a symbolic link, wherever it points (never followed)
    special  REL      a FIFO, a device or a socket
    ...               and what the verifier says of each later replan

Files allowed to differ between identical builds (`UNSTABLE`) are not compared.
"""

from __future__ import annotations

import hashlib
import posixpath
from collections.abc import Callable, Mapping
from pathlib import Path

from missionc.output.files import MAX_BUILD_FILE_BYTES, Kind, UnsafeFile, entries, read_inside

UNSTABLE = frozenset({"build_results.json"})
"""Files allowed to differ between identical builds (timings, host, versions)."""

REPLAN_ROOT = "replan"
"""The folder of a build (or of a replanned build) that `missionc replan` writes into."""

SUB_BUILD_ROOTS = ("replan", "contingencies")

Verifier = Callable[[str], list[str]]
"""Given a later replan's folder (relative), the lines of what is wrong with it."""


def _sub_builds(files: Mapping[str, object]) -> set[str]:
    """The build itself ("") and its sub-builds (`replan/<e>`, `contingencies/<row>`...)."""
    out = {""}
    for rel in files:
        parts = rel.split("/")
        for i in range(len(parts) - 2):
            if parts[i] in SUB_BUILD_ROOTS and parts[i + 2] == "manifest.json":
                out.add("/".join(parts[: i + 2]))
    return out


def _folders(files: Mapping[str, object]) -> set[str]:
    out = set()
    for rel in files:
        parent = posixpath.dirname(rel)
        while parent:
            out.add(parent)
            parent = posixpath.dirname(parent)
    return out


def _later_replan(rel: str, builds: set[str]) -> bool:
    """Whether folder `rel` is where `missionc replan` puts a replan of one of `builds`."""
    parent = posixpath.dirname(rel)
    return posixpath.basename(parent) == REPLAN_ROOT and posixpath.dirname(parent) in builds


def _same(target: Path, rel: str, want: bytes | str) -> bool:
    """Whether the file `rel` on disk is `want` (its bytes, or the SHA-256 of its bytes)."""
    try:
        if isinstance(want, str):
            data = read_inside(target, rel, MAX_BUILD_FILE_BYTES)
            return hashlib.sha256(data).hexdigest() == want
        return read_inside(target, rel, len(want)) == want
    except UnsafeFile:  # longer than it should be, or replaced since it was listed
        return False


def differences(
    target: Path, files: Mapping[str, bytes | str], verify_later: Verifier | None = None
) -> list[str]:
    """The differences of the module docstring (all of them, sorted by path); a file of
    `files` is given by its bytes or by the SHA-256 of its bytes (hex). OSError when a
    folder cannot be listed."""
    target = Path(target)
    if not target.is_dir() or target.is_symlink():
        return [f"missing  {rel}" for rel in sorted(files) if rel not in UNSTABLE]
    builds = _sub_builds(files)
    folders = _folders(files)
    found: dict[str, str] = {}
    skip: list[str] = []  # folders whose content is reported as a whole
    later: list[str] = []
    on_disk: set[str] = set()
    for e in entries(target):
        if any(e.rel.startswith(s + "/") for s in skip):
            continue
        if e.kind is Kind.SYMLINK:
            found[e.rel] = f"symlink  {e.rel}"
        elif e.kind is Kind.OTHER:
            found[e.rel] = f"special  {e.rel}"
        elif e.kind is Kind.FOLDER:
            if e.rel in folders or e.rel in {posixpath.join(b, REPLAN_ROOT) for b in builds}:
                continue
            skip.append(e.rel)
            if _later_replan(e.rel, builds) and verify_later is not None:
                later.append(e.rel)
                builds.add(e.rel)
            else:
                found[e.rel] = f"extra    {e.rel}/"
        else:
            on_disk.add(e.rel)
            if e.rel in UNSTABLE:
                continue
            if e.rel not in files:
                found[e.rel] = f"extra    {e.rel}"
            elif not _same(target, e.rel, files[e.rel]):
                found[e.rel] = f"changed  {e.rel}"
    for rel in files:
        if rel not in on_disk and rel not in UNSTABLE and rel not in found:
            found[rel] = f"missing  {rel}"
    for rel in later:
        assert verify_later is not None
        for i, line in enumerate(verify_later(rel)):
            found[f"{rel}/\x00{i}"] = line
    return [found[k] for k in sorted(found)]
