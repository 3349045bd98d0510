"""Loading a mission file: bytes → YAML with positions → schema → resolved Mission IR.

Input: a path (or text and a display name). Output: a `Mission` (and with
`load_mission_files`, the bytes of every file read for it: the mission file and a tower CSV
it names, which a build folder can keep); or a `MissionError` whose diagnostics (MC1xx for
syntax and shape, MC2xx for meaning) point at file:line:col, in the mission file or in the
CSV.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path, PurePath

from missionc.check.resolve import resolve
from missionc.diagnostics import DiagnosticSink, MissionError
from missionc.ir.mission import Mission
from missionc.ir.span import Span
from missionc.syntax import formula_parser
from missionc.syntax.schema import validate
from missionc.syntax.yaml_source import load_yaml


def read_source(path: str | Path) -> tuple[str, str]:
    """(text, sha256 of the bytes) of a mission file; MC105 if unreadable or not UTF-8."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        sink = DiagnosticSink()
        sink.error("MC105", f"cannot read {p}: {exc.strerror}", None, hint="check the path")
        raise MissionError(sink.items) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        sink = DiagnosticSink()
        sink.error(
            "MC105",
            "the mission file is not valid UTF-8",
            Span(str(p), line, col),
            hint="save the file as UTF-8",
        )
        raise MissionError(sink.items) from None
    return text, hashlib.sha256(raw).hexdigest()


@dataclass(frozen=True)
class LoadedMission:
    """A mission and every file the loader read for it: the mission file and the files it
    names (a tower CSV), by path relative to the mission file's folder, with their bytes."""

    mission: Mission
    files: Mapping[str, bytes]


class _Inputs:
    """Reads the files a mission file names, relative to its folder, and keeps their bytes."""

    def __init__(self, mission_file: str) -> None:
        self.folder = PurePath(mission_file).parent
        self.read: dict[str, bytes] = {}

    def __call__(self, ref: str) -> tuple[str, bytes]:
        path = Path(self.folder) / ref
        data = path.read_bytes()
        self.read[ref] = data
        return str(path), data


class SuppliedInputs:
    """Serves the files a mission file names from bytes read elsewhere (by the client of a
    cluster), under the paths `_Inputs` would show them; a file not supplied is an OSError."""

    def __init__(self, mission_file: str, files: Mapping[str, bytes]) -> None:
        self.folder = PurePath(mission_file).parent
        self.files = dict(files)

    def __call__(self, ref: str) -> tuple[str, bytes]:
        if ref not in self.files:
            raise FileNotFoundError(2, "not sent with the mission file")
        return str(Path(self.folder) / ref), self.files[ref]


def named_inputs(path: str | Path, text: str) -> dict[str, bytes]:
    """The files the mission file at `path` (its `text`) names, read here by their path
    relative to its folder; those read before a mission that does not load stopped."""
    inputs = _Inputs(str(path))
    try:
        load_mission_text(text, str(path), None, inputs)
    except MissionError:
        pass
    return dict(inputs.read)


def load_mission_text(
    text: str,
    file: str,
    sha256: str | None = None,
    read_input: Callable[[str], tuple[str, bytes]] | None = None,
) -> Mission:
    """Parse, validate and resolve mission text; `file` names it in diagnostics and
    `read_input` reads the files it names (relative to its folder; none by default)."""
    if sha256 is None:
        sha256 = hashlib.sha256(text.encode("utf-8")).hexdigest()
    if "\x00" in text:
        sink = DiagnosticSink()
        line = text[: text.index("\x00")].count("\n") + 1
        sink.error("MC101", "the mission file contains a NUL character", Span(file, line, 1))
        raise MissionError(sink.items)
    data, smap = load_yaml(text, file)
    if not isinstance(data, dict):
        sink = DiagnosticSink()
        sink.error(
            "MC102",
            "the mission file must be a mapping of fields",
            smap.span(()),
            hint="start with `mission: <name>`",
        )
        raise MissionError(sink.items)
    problems = validate(data, smap)
    if problems:
        raise MissionError(problems)
    return resolve(
        data,
        smap,
        sha256,
        formula_parser.parse_formula,
        formula_parser.check_formula,
        read_input,
    )


def load_mission_files(path: str | Path) -> LoadedMission:
    """Load and check the mission file at `path`, and keep every file read for it."""
    text, sha = read_source(path)
    inputs = _Inputs(str(path))
    mission = load_mission_text(text, str(path), sha, inputs)
    files = {Path(path).name: text.encode("utf-8"), **inputs.read}
    return LoadedMission(mission, files)


def load_mission(path: str | Path) -> Mission:
    """Load and check the mission file at `path` (and the files it names)."""
    return load_mission_files(path).mission
