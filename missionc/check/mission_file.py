"""Loading a mission file: bytes → YAML with positions → schema → resolved Mission IR.

Input: a path (or text and a display name, or the `Inputs` to read it from). Output: a
`Mission` (and with `load_mission_files`, every file read for it: the mission file and a
tower CSV it names, which the build copies into its folder); or a `MissionError` whose
diagnostics (MC1xx for syntax and shape, MC2xx for meaning) point at file:line:col in the
mission file or the CSV, at most `limits.MAX_DIAGNOSTICS` of them (a note counts the rest),
and whose `sources` hold the text of those files, the only text diagnostics may quote.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from missionc.check import buildable
from missionc.check.inputs import (
    FileInputs,
    Inputs,
    StoredSource,
    SuppliedInputs,
    decode,
    source_files,
)
from missionc.check.resolve import resolve
from missionc.diagnostics import Diagnostic, DiagnosticSink, MissionError, Severity
from missionc.ir.mission import Mission
from missionc.ir.span import Span
from missionc.syntax import formula_parser, limits
from missionc.syntax.schema import validate
from missionc.syntax.yaml_source import load_yaml


def read_source(path: str | Path) -> tuple[str, str]:
    """(text, sha256 of the bytes) of a mission file; MC105 if unreadable, not a regular file
    or not UTF-8, MC107 if larger than `limits.MAX_FILE_BYTES`."""
    inputs = FileInputs(path)
    raw = inputs.read(inputs.mission_rel)
    return decode(inputs, inputs.mission_rel, raw), hashlib.sha256(raw).hexdigest()


def _capped(diagnostics: tuple[Diagnostic, ...], file: str) -> list[Diagnostic]:
    """The first `MAX_DIAGNOSTICS` diagnostics (in file order) and a note counting the rest."""
    if len(diagnostics) <= limits.MAX_DIAGNOSTICS:
        return list(diagnostics)
    rest = len(diagnostics) - limits.MAX_DIAGNOSTICS
    kept = list(diagnostics[: limits.MAX_DIAGNOSTICS])
    last = kept[-1].span or Span(file, 1, 1)
    kept.append(
        Diagnostic(
            "MC107",
            f"{rest} more diagnostic(s) not shown",
            last,
            "fix the ones above first",
            Severity.NOTE,
        )
    )
    return kept


def _not_text(text: str, file: str) -> None:
    size = len(text.encode("utf-8", errors="surrogatepass"))
    if size > limits.MAX_FILE_BYTES:
        raise MissionError(
            [
                Diagnostic(
                    "MC107",
                    f"the mission file is {size:,} bytes, more than the "
                    f"{limits.MAX_FILE_BYTES:,} a mission file may have",
                    Span(file, 1, 1),
                    "is this the mission file? A mission file is a few kilobytes",
                )
            ]
        )
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise MissionError(
            [
                Diagnostic(
                    "MC101",
                    "the mission file contains a NUL character",
                    Span(file, line, 1),
                    "is this a text file? Save the mission as UTF-8 text",
                )
            ]
        )


def _load(text: str, file: str, sha256: str, inputs: Inputs | None) -> Mission:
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
    problems = validate(data, smap) or buildable.before_resolve(data, smap)
    if problems:
        raise MissionError(problems)
    mission = resolve(
        data,
        smap,
        sha256,
        formula_parser.parse_formula,
        formula_parser.check_formula,
        inputs=inputs,
    )
    problems = buildable.after_resolve(mission, smap)
    if problems:
        raise MissionError(problems)
    return mission


def load_mission_text(
    text: str, file: str, sha256: str | None = None, inputs: Inputs | None = None
) -> Mission:
    """Parse, validate and resolve mission text; `file` names it in diagnostics, `inputs`
    reads the files it names (none without it)."""
    if sha256 is None:
        sha256 = hashlib.sha256(text.encode("utf-8", errors="surrogatepass")).hexdigest()
    _not_text(text, file)  # not text to quote: no source in its diagnostics
    try:
        return _load(text, file, sha256, inputs)
    except MissionError as exc:
        raise MissionError(_capped(exc.diagnostics, file), _sources(text, file, inputs)) from None


def _sources(text: str, file: str, inputs: Inputs | None) -> dict[str, str]:
    """The texts diagnostics may quote: the mission file's and those of the files it names
    that were read (a tower CSV), under the names their spans use."""
    out = {file: text}
    if inputs is not None:
        for f in inputs.files:
            if f.path != inputs.mission_rel:
                out[inputs.where(f.path)] = f.data.decode("utf-8", errors="replace")
    return out


def load_inputs(inputs: Inputs) -> Mission:
    """Load the mission whose files `inputs` reads (the mission file first)."""
    raw = inputs.read(inputs.mission_rel)
    text = decode(inputs, inputs.mission_rel, raw)
    return load_mission_text(text, inputs.mission_name, hashlib.sha256(raw).hexdigest(), inputs)


@dataclass(frozen=True)
class LoadedMission:
    """A mission and every file the loader read for it: `files`, the mission file and the
    files it names (a tower CSV) by path relative to the mission file's folder, with their
    bytes; `stored`, their copy for the build folder's source/."""

    mission: Mission
    files: Mapping[str, bytes]
    stored: StoredSource


def load_mission_files(
    path: str | Path, supplied: Mapping[str, bytes] | None = None
) -> LoadedMission:
    """Load and check the mission file at `path`, and keep every file read for it; with
    `supplied`, the files were read elsewhere (by the client of a cluster) and are served
    from these bytes, by path relative to the mission file's folder."""
    inputs = FileInputs(path) if supplied is None else SuppliedInputs(path, supplied)
    mission = load_inputs(inputs)
    files = {f.path: f.data for f in inputs.files}
    return LoadedMission(mission, files, source_files(inputs))


def read_inputs(path: str | Path) -> dict[str, bytes]:
    """The bytes of the mission file at `path` and of the files it names, by path relative
    to its folder, as far as they could be read: a mission that does not load stops the
    reading there (its build reports why)."""
    inputs = FileInputs(path)
    try:
        load_inputs(inputs)
    except MissionError:
        pass
    return {f.path: f.data for f in inputs.files}


def load_mission(path: str | Path) -> Mission:
    """Load and check the mission file at `path` (and the files it names)."""
    return load_mission_files(path).mission
