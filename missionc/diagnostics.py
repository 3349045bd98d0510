"""Diagnostics: coded messages with a source span and a hint, and their renderers.

Input: diagnostics collected by any stage. Output: text for humans (`file:line:col:
error[MC204]: ...` with the source line and a caret), JSON, or GitHub annotations.
"""

from __future__ import annotations

import difflib
import enum
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources

from missionc.ir.span import Span


class Severity(enum.Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding: `code` is MCnnn (1xx syntax, 2xx semantics, 3xx assignment, 4xx
    trajectory and verification, 5xx emission)."""

    code: str
    message: str
    span: Span | None = None
    hint: str | None = None
    severity: Severity = Severity.ERROR
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not (len(self.code) == 5 and self.code.startswith("MC") and self.code[2:].isdigit()):
            raise ValueError(f"diagnostic code must look like MC123, got {self.code!r}")

    def sort_key(self) -> tuple[str, int, int, str, str]:
        s = self.span
        return (
            s.file if s else "",
            s.line if s else 0,
            s.column if s else 0,
            self.code,
            self.message,
        )


class MissionError(Exception):
    """Raised by a stage that found errors; carries every diagnostic it collected and the
    text of the files they point into (`sources`: file → text, the only text a renderer
    quotes; a diagnostic never shows a line of a file the loader did not parse)."""

    def __init__(
        self, diagnostics: Sequence[Diagnostic], sources: Mapping[str, str] | None = None
    ) -> None:
        self.diagnostics = tuple(sorted(diagnostics, key=Diagnostic.sort_key))
        self.sources = dict(sources or {})
        super().__init__("; ".join(f"{d.code}: {d.message}" for d in self.diagnostics))

    def __reduce__(self) -> tuple[type[MissionError], tuple[object, ...]]:
        """Pickled whole (a build in a worker process raises it to the parent)."""
        return (MissionError, (self.diagnostics, self.sources))


@dataclass
class DiagnosticSink:
    """Collects the diagnostics of one stage; `check()` raises if any is an error."""

    items: list[Diagnostic] = field(default_factory=list)

    def error(
        self,
        code: str,
        message: str,
        span: Span | None = None,
        hint: str | None = None,
        notes: tuple[str, ...] = (),
    ) -> None:
        self.items.append(Diagnostic(code, message, span, hint, Severity.ERROR, notes))

    def warning(
        self, code: str, message: str, span: Span | None = None, hint: str | None = None
    ) -> None:
        self.items.append(Diagnostic(code, message, span, hint, Severity.WARNING))

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.items.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.severity is Severity.ERROR for d in self.items)

    def check(self) -> None:
        if self.has_errors:
            raise MissionError(self.items)


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A hint naming the closest candidate, or None when nothing is close."""
    pool = sorted(set(candidates))
    close = difflib.get_close_matches(name, pool, n=1, cutoff=0.6)
    if close:
        return f"did you mean `{close[0]}`?"
    if pool and len(pool) <= 8:
        return "known names: " + ", ".join(f"`{c}`" for c in pool)
    return None


QUOTE_WIDTH = 160
"""Characters of a source line quoted under a diagnostic (a window around the column)."""


def _quote(line: str, span: Span) -> list[str]:
    """The source line (a window of it around the span when it is long) and a caret."""
    text = line.replace("\t", " ")
    col = span.column - 1
    width = 1
    if span.end_line == span.line and span.end_column > span.column:
        width = span.end_column - span.column
    start = 0
    if len(text) > QUOTE_WIDTH:
        start = max(0, min(col - QUOTE_WIDTH // 3, len(text) - QUOTE_WIDTH))
        text = text[start : start + QUOTE_WIDTH]
    col -= start
    width = max(1, min(width, len(text) - col))
    gutter = f"{span.line:>4} | "
    return [gutter + text, " " * (len(gutter) + col) + "^" * width]


def render_human(diags: Sequence[Diagnostic], sources: Mapping[str, str]) -> str:
    """Compiler-style text: location, severity and code, the source line and a caret
    (quoted from `sources` only)."""
    out: list[str] = []
    split: dict[str, list[str]] = {}
    for d in diags:
        loc = f"{d.span}: " if d.span else ""
        out.append(f"{loc}{d.severity.value}[{d.code}]: {d.message}")
        if d.span and d.span.file in sources:
            if d.span.file not in split:
                split[d.span.file] = sources[d.span.file].splitlines()
            lines = split[d.span.file]
            if 1 <= d.span.line <= len(lines):
                out.extend(_quote(lines[d.span.line - 1], d.span))
        for note in d.notes:
            out.append(f"  note: {note}")
        if d.hint:
            out.append(f"  hint: {d.hint}")
    return "\n".join(out)


def to_json(d: Diagnostic) -> dict[str, object]:
    span = None
    if d.span:
        span = {
            "file": d.span.file,
            "line": d.span.line,
            "column": d.span.column,
            "end_line": d.span.end_line,
            "end_column": d.span.end_column,
        }
    return {
        "code": d.code,
        "severity": d.severity.value,
        "message": d.message,
        "span": span,
        "hint": d.hint,
        "notes": list(d.notes),
    }


def render_json(diags: Sequence[Diagnostic]) -> str:
    return json.dumps([to_json(d) for d in diags], indent=2, sort_keys=True)


def render_github(diags: Sequence[Diagnostic]) -> str:
    """GitHub Actions workflow commands (`::error file=...,line=...::message`)."""

    def esc(s: str) -> str:
        return s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")

    out = []
    for d in diags:
        kind = {"error": "error", "warning": "warning", "note": "notice"}[d.severity.value]
        props = [f"title={d.code}"]
        if d.span:
            props = [f"file={d.span.file}", f"line={d.span.line}", f"col={d.span.column}", *props]
        msg = d.message + (f" (hint: {d.hint})" if d.hint else "")
        out.append(f"::{kind} {','.join(props)}::{esc(msg)}")
    return "\n".join(out)


def explain(code: str) -> str | None:
    """The explanation page of a code (`missionc/explain/MCnnn.md`), or None."""
    page = resources.files("missionc").joinpath("explain", f"{code.upper()}.md")
    return page.read_text(encoding="utf-8") if page.is_file() else None


def known_codes() -> list[str]:
    folder = resources.files("missionc").joinpath("explain")
    return sorted(p.name[:-3] for p in folder.iterdir() if p.name.endswith(".md"))
