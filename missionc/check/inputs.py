"""The files a mission is loaded from: read once, as data, and recorded.

A mission comes from its mission file and the files it names (paths relative to the mission
file, such as a tower survey). `Inputs.read(rel, span)` reads one of them and records it
(`Inputs.files`, the mission file first), so that a build copies exactly what its mission was
loaded from into `<mission>/source/` (`source_files`), and `missionc replan` loads the same
mission again from that copy (`StoredInputs`), never from anywhere else.

- `FileInputs(path)`: from the file system, relative to the mission file's folder. Regular
  files only (a FIFO would block, /dev/zero never ends), each at most
  `limits.MAX_FILE_BYTES`: MC105 when a file cannot be read or is not a regular file, MC107
  when it is too large.
- `StoredInputs(folder, mission, hashes)`: from a build folder: only the files its manifest
  records, inside its `source/`, no symbolic link on the way, each with the SHA-256 the
  manifest records (MC606 otherwise).
"""

from __future__ import annotations

import hashlib
import os
import posixpath
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.span import Span
from missionc.output.files import UnsafeFile, inside, read_inside, read_regular
from missionc.syntax import limits

SOURCE_DIR = "source"
"""The folder of a build that holds the copies of its inputs."""


@dataclass(frozen=True, slots=True)
class InputFile:
    """One file a mission was loaded from: its path relative to the mission file's folder
    (POSIX, normalised; the mission file is just its own name) and its bytes."""

    path: str
    data: bytes

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.data).hexdigest()


class Inputs(ABC):
    """Reads the inputs of one mission and records each file read."""

    def __init__(self) -> None:
        self.files: list[InputFile] = []

    @abstractmethod
    def where(self, rel: str) -> str:
        """How diagnostics name the input `rel` (relative to the mission file's folder)."""

    @abstractmethod
    def _read(self, rel: str, span: Span | None, unreadable: str) -> bytes:
        """The bytes of input `rel`, or MissionError."""

    def read(self, rel: str, span: Span | None = None, unreadable: str = "MC105") -> bytes:
        """The bytes of input `rel` (relative to the mission file's folder); `span` is where
        the mission names it, `unreadable` the code when it cannot be read (MC105 for the
        mission file, MC231 for a tower CSV). Each file is read once: a second read gives
        the same bytes."""
        key = posixpath.normpath(rel)
        for f in self.files:
            if f.path == key:
                return f.data
        data = self._read(key, span, unreadable)
        self.files.append(InputFile(key, data))
        return data

    @property
    def mission_name(self) -> str:
        """The mission file's own path as named in diagnostics."""
        return self.where(self.mission_rel)

    @property
    @abstractmethod
    def mission_rel(self) -> str:
        """The mission file's path relative to its own folder (its name)."""


def _unreadable(
    where: str, why: str, span: Span | None, hint: str, code: str = "MC105"
) -> NoReturn:
    raise MissionError([Diagnostic(code, f"cannot read `{where}`: {why}", span, hint)])


def _too_large(where: str, why: str, span: Span) -> NoReturn:
    """MC107: an input file larger than `limits.MAX_FILE_BYTES`."""
    _unreadable(
        where, why, span, f"input files are at most {limits.MAX_FILE_BYTES:,} bytes", "MC107"
    )


class FileInputs(Inputs):
    """Inputs from the file system (see the module docstring)."""

    def __init__(self, mission_path: str | Path) -> None:
        super().__init__()
        self.path = Path(mission_path)
        self.base = self.path.parent

    @property
    def mission_rel(self) -> str:
        return self.path.name

    def where(self, rel: str) -> str:
        return str(self.path) if rel == self.path.name else str(self.base / rel)

    def _read(self, rel: str, span: Span | None, unreadable: str) -> bytes:
        where = self.where(rel)
        at = span or Span(where, 1, 1)
        try:
            return read_regular(self.base / rel, limits.MAX_FILE_BYTES)
        except UnsafeFile as exc:
            if "larger" in exc.reason:
                _too_large(where, exc.reason, at)
            _unreadable(where, exc.reason, at, "give the path of a regular file", unreadable)
        except OSError as exc:
            _unreadable(where, exc.strerror or str(exc), at, "check the path", unreadable)

    def stored_root(self) -> str:
        """The folder under `source/` that stands for the mission file's folder: deep
        enough that every input (`../survey.csv` included) has its place inside `source/`."""
        ups = max((len(_leading_ups(f.path)) for f in self.files), default=0)
        names = self.base.resolve().parts[1:]
        kept = names[len(names) - ups :] if ups else ()
        return posixpath.join(SOURCE_DIR, *kept)


class SuppliedInputs(FileInputs):
    """Inputs read elsewhere (by the client of a cluster) and sent as bytes: named as
    `FileInputs` of the same path names them; a file not sent cannot be read (`unreadable`)."""

    def __init__(self, mission_path: str | Path, files: Mapping[str, bytes]) -> None:
        super().__init__(mission_path)
        self.supplied = {posixpath.normpath(k): v for k, v in files.items()}

    def _read(self, rel: str, span: Span | None, unreadable: str) -> bytes:
        where = self.where(rel)
        at = span or Span(where, 1, 1)
        data = self.supplied.get(rel)
        if data is None:
            _unreadable(
                where,
                "it was not sent with the mission file",
                at,
                "build the mission where its files can be read",
                unreadable,
            )
        if len(data) > limits.MAX_FILE_BYTES:
            _too_large(where, f"it is larger than {limits.MAX_FILE_BYTES:,} bytes", at)
        return data


def _leading_ups(rel: str) -> list[str]:
    parts = rel.split("/")
    ups: list[str] = []
    while parts and parts[0] == "..":
        ups.append(parts.pop(0))
    return ups


@dataclass(frozen=True, slots=True)
class StoredSource:
    """The copy of a mission's inputs in its build folder: `mission`, the mission file's
    path in the folder, and `files`, {path in the folder: bytes}, all under `source/`."""

    mission: str
    files: Mapping[str, bytes]


def source_files(inputs: FileInputs) -> StoredSource:
    """The copy of the inputs `inputs` read, for the build folder (paths relative to it)."""
    root = inputs.stored_root()
    out = {posixpath.normpath(posixpath.join(root, f.path)): f.data for f in inputs.files}
    return StoredSource(posixpath.join(root, inputs.mission_rel), out)


class StoredInputs(Inputs):
    """Inputs from a build folder's `source/` (see the module docstring). `mission` is the
    mission file's path in the folder, `hashes` the manifest's SHA-256 per path."""

    def __init__(self, folder: Path, mission: str, hashes: Mapping[str, object]) -> None:
        super().__init__()
        self.folder = Path(folder)
        self.mission = mission
        self.hashes = hashes
        self.base = posixpath.dirname(mission)

    @property
    def mission_rel(self) -> str:
        return posixpath.basename(self.mission)

    def where(self, rel: str) -> str:
        return str(self.folder / posixpath.normpath(posixpath.join(self.base, rel)))

    def _fail(self, message: str) -> NoReturn:
        raise MissionError(
            [
                Diagnostic(
                    "MC606",
                    message,
                    None,
                    "build the mission again (`missionc build MISSION -o DIR`)",
                )
            ]
        )

    def _read(self, rel: str, span: Span | None, unreadable: str) -> bytes:
        path = inside(posixpath.join(self.base, rel))
        if path is None or not path.startswith(SOURCE_DIR + "/"):
            self._fail(f"the input `{rel}` of the build in `{self.folder}` is not in its source/")
        want = self.hashes.get(path)
        if not isinstance(want, str):
            self._fail(f"the manifest of `{self.folder}` records no SHA-256 of `{path}`")
        try:
            data = read_inside(self.folder, path, limits.MAX_FILE_BYTES)
        except UnsafeFile as exc:
            self._fail(f"`{path}` in `{self.folder}` is not read: {exc.reason}")
        except OSError as exc:
            self._fail(f"`{path}` in `{self.folder}` cannot be read: {exc.strerror or exc}")
        if hashlib.sha256(data).hexdigest() != want:
            self._fail(
                f"`{path}` in `{self.folder}` changed since the build (its SHA-256 is "
                "not the manifest's)"
            )
        return data


def decode(inputs: Inputs, rel: str, data: bytes) -> str:
    """`data` as UTF-8 text (MC105 at the first byte that is not)."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        where = inputs.where(rel)
        raise MissionError(
            [
                Diagnostic(
                    "MC105",
                    f"`{os.path.basename(where)}` is not valid UTF-8",
                    Span(where, line, col),
                    "save the file as UTF-8",
                )
            ]
        ) from None
