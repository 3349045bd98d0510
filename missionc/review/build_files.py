"""A build as files: relative POSIX paths → bytes, read lazily from a folder or held in memory.

Input: a build folder, or the `{path: bytes}` a build produced before writing it. Output:
a read-only mapping, the views of its sub-builds (a replan per event, a contingency row)
and the list of files that belong to the build itself (not to a sub-build).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path

from missionc.output.files import MAX_BUILD_FILE_BYTES, Kind, UnsafeFile, entries, read_inside

UNSTABLE = frozenset({"build_results.json"})
"""Files that differ between identical builds (timings, host): never compared."""

SUB_BUILD_ROOTS = ("replan", "contingencies")
"""Folders whose children are builds of their own (with their own `manifest.json`)."""

DERIVED_ROOTS = ("pictures",)
DERIVED_FILES = frozenset({"report.html"})
"""Views drawn from the other files: a change there follows from a change elsewhere."""


class FolderFiles(Mapping[str, bytes]):
    """The regular files under `root` (recursively), read when asked for; a symbolic link
    is neither followed nor listed, a file that is no longer regular reads as empty."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self._paths = (
            sorted(e.rel for e in entries(self.root) if e.kind is Kind.FILE)
            if self.root.is_dir()
            else []
        )
        self._set = frozenset(self._paths)

    def __getitem__(self, rel: str) -> bytes:
        if rel not in self._set:
            raise KeyError(rel)
        try:
            return read_inside(self.root, rel, MAX_BUILD_FILE_BYTES)
        except UnsafeFile:
            return b""

    def __iter__(self) -> Iterator[str]:
        return iter(self._paths)

    def __len__(self) -> int:
        return len(self._paths)

    def __contains__(self, rel: object) -> bool:
        return rel in self._set


class SubFiles(Mapping[str, bytes]):
    """The files of `parent` under `prefix/`, with the prefix removed."""

    def __init__(self, parent: Mapping[str, bytes], prefix: str) -> None:
        self.parent = parent
        self.prefix = prefix.rstrip("/") + "/"
        self._paths = sorted(k[len(self.prefix) :] for k in parent if k.startswith(self.prefix))
        self._set = frozenset(self._paths)

    def __getitem__(self, rel: str) -> bytes:
        if rel not in self._set:
            raise KeyError(rel)
        return self.parent[self.prefix + rel]

    def __iter__(self) -> Iterator[str]:
        return iter(self._paths)

    def __len__(self) -> int:
        return len(self._paths)

    def __contains__(self, rel: object) -> bool:
        return rel in self._set


def sub_builds(files: Mapping[str, bytes]) -> tuple[str, ...]:
    """Folders `replan/<event>` and `contingencies/<row>` holding a `manifest.json`."""
    out = set()
    for rel in files:
        parts = rel.split("/")
        if len(parts) == 3 and parts[0] in SUB_BUILD_ROOTS and parts[2] == "manifest.json":
            out.add(f"{parts[0]}/{parts[1]}")
    return tuple(sorted(out))


def own_files(files: Mapping[str, bytes]) -> tuple[str, ...]:
    """The build's own files: not those of a sub-build, not the unstable ones."""
    subs = tuple(s + "/" for s in sub_builds(files))
    return tuple(rel for rel in sorted(files) if rel not in UNSTABLE and not rel.startswith(subs))


def is_derived(rel: str) -> bool:
    """A picture or the report: drawn from the other files."""
    return rel in DERIVED_FILES or rel.split("/", 1)[0] in DERIVED_ROOTS
