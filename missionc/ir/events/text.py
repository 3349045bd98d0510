"""Events written on the command line: text → Event, and an event's file name.

Words are separated by spaces; a time is seconds on the mission clock (`48`, `48s` or
`48 s`); names are those of the mission file. The forms are each kind's `SYNTAX`
(`<key>` a word, `[<key>]` an optional last word, other words literal; a choice is shown
with its values):

    <drone> fails at <time> [land_here|land_at_station]
    drone_failure <drone> <time> [land_here|land_at_station]
    install_failure <target> [<time>]        (default time: the end of its hold)
    station_closed <station> <time>
    drone_delay <drone> <time> <delay>

Errors: MC603 (the text fits no form, or a word is not what its place wants), MC604 (a name
the mission does not define), located in the pseudo-file `--event` (line 1, the column of
the word), which the command line shows with the text and a caret.
"""

from __future__ import annotations

import dataclasses
import enum
import re

from missionc.diagnostics import DiagnosticSink, did_you_mean
from missionc.ir.events import KINDS, Event, Pool, kind_name
from missionc.ir.events.fields import C
from missionc.ir.mission import Mission
from missionc.ir.span import Span

ORIGIN = "--event"
"""The file name of a command-line event's spans (`--event:1:COL`)."""


class _Choices:
    """A FieldReader that notes the values of each choice a kind reads (placeholders for the
    rest)."""

    def __init__(self) -> None:
        self.values: dict[str, list[str]] = {}

    def ref(self, pool: Pool, key: str | None = None) -> str:
        return ""

    def instant(self, key: str) -> float:
        return 0.0

    def optional_instant(self, key: str) -> float | None:
        return None

    def duration(self, key: str) -> float:
        return 0.0

    def choice(self, key: str, default: C) -> C:
        self.values[key] = [str(v.value) for v in type(default)]
        return default


def forms(kind: type[Event]) -> list[str]:
    """The command-line forms of a kind as a person reads them: a choice's values in place of
    its `<key>` (`[land_here|land_at_station]`)."""
    probe = _Choices()
    kind.read("", probe)
    out = []
    for form in kind.SYNTAX:
        for key, values in probe.values.items():
            form = form.replace(f"<{key}>", "|".join(values))
        out.append(form)
    return out


SYNTAX = ", ".join(f"`{form}`" for kind in KINDS for form in forms(kind))
"""Every form, for hints."""

_NUM = re.compile(r"^(\d+(?:\.\d*)?|\.\d+)(?:s)?$")


class Words:
    """The words of an event text, each with its 1-based column (`48 s` is one word)."""

    def __init__(self, text: str, origin: str = ORIGIN) -> None:
        self.origin, self.text = origin, text
        found: list[tuple[str, int, int]] = []
        for m in re.finditer(r"[^\s,]+", text):
            w, a, b = m.group(), m.start(), m.end()
            if w == "s" and found and _NUM.match(found[-1][0]):
                prev, pa, _ = found[-1]
                found[-1] = (prev + "s", pa, b)
            else:
                found.append((w, a, b))
        self.words = [w for w, _, _ in found]
        self.cols = [(a, b) for _, a, b in found]

    def span(self, i: int | None = None) -> Span:
        """The span of word i, or of the whole text."""
        if i is None or not 0 <= i < len(self.cols):
            return Span(self.origin, 1, 1, 1, max(len(self.text), 1) + 1)
        a, b = self.cols[i]
        return Span(self.origin, 1, a + 1, 1, b + 1)


def bind(form: str, words: list[str]) -> dict[str, int] | None:
    """The index of the word of each `<key>` of `form` when `words` fit it, else None."""
    tokens = form.split()
    required = sum(1 for t in tokens if not t.startswith("["))
    if not required <= len(words) <= len(tokens):
        return None
    at: dict[str, int] = {}
    for i, (token, word) in enumerate(zip(tokens, words, strict=False)):
        token = token.strip("[]")
        if token.startswith("<"):
            at[token[1:-1]] = i
        elif word != token:
            return None
    return at


class _WordFields:
    """The FieldReader of command-line words bound to a form (MC603, MC604)."""

    def __init__(self, w: Words, at: dict[str, int], mission: Mission, sink: DiagnosticSink):
        self.w, self.at, self.sink = w, at, sink
        self.pools: dict[Pool, list[str]] = {
            "drone": [d.name for d in mission.drones],
            "target": [t.name for t in mission.targets],
            "station": [s.name for s in mission.stations],
        }

    def ref(self, pool: Pool, key: str | None = None) -> str:
        i = self.at[key or pool]
        word, names = self.w.words[i], self.pools[pool]
        if word not in names:
            self.sink.error(
                "MC604",
                f"the mission has no {pool} `{word}`",
                self.w.span(i),
                hint=did_you_mean(word, names) or f"{pool}s: {', '.join(names)}",
            )
        return word

    def instant(self, key: str) -> float:
        i = self.at[key]
        m = _NUM.match(self.w.words[i])
        if m is None:
            self.sink.error(
                "MC603",
                f"<{key}> must be a number of seconds, got `{self.w.words[i]}`",
                self.w.span(i),
                hint=SYNTAX,
            )
            return 0.0
        return float(m.group(1))

    def optional_instant(self, key: str) -> float | None:
        return self.instant(key) if key in self.at else None

    def duration(self, key: str) -> float:
        return self.instant(key)

    def choice(self, key: str, default: C) -> C:
        if key not in self.at:
            return default
        i = self.at[key]
        options = list(type(default))
        for value in options:
            if self.w.words[i] == value.value:
                return value
        self.sink.error(
            "MC603",
            f"unknown {key} `{self.w.words[i]}`",
            self.w.span(i),
            hint=" or ".join(str(o.value) for o in options),
        )
        return default


class _Label:
    """The FieldWriter of an event's file name: its kind, then its fields."""

    def __init__(self, kind: str) -> None:
        self.parts = [kind]

    def ref(self, pool: Pool, name: str, key: str | None = None) -> None:
        self.parts.append(name)

    def instant(self, key: str, t: float | None) -> None:
        if t is not None:
            self.parts.append(f"{t:g}s")

    def duration(self, key: str, seconds: float) -> None:
        self.parts.append(f"by{seconds:g}s")

    def choice(self, key: str, value: enum.Enum, default: enum.Enum) -> None:
        if value != default:
            self.parts.append(str(value.value))


def event_name(e: Event) -> str:
    """A file-name-safe name for a command-line event: kind, subject, time, and what else
    tells two events apart (a `land_here` failure, a delay's length), e.g.
    `drone_failure-d1-40s-land_here`, `drone_delay-d2-30s-by10s`."""
    label = _Label(kind_name(type(e)))
    e.write(label)
    return re.sub(r"[^A-Za-z0-9_.-]", "_", "-".join(label.parts))


def parse_event(text: str, mission: Mission, *, origin: str = ORIGIN) -> Event:
    """One command-line event (the forms of the module docstring) → Event, named by
    `event_name`, its span in the pseudo-file `origin` (line 1, the columns of the text).
    Raises MissionError (MC603, MC604) pointing at the word at fault."""
    sink = DiagnosticSink()
    w = Words(text, origin)
    for kind in KINDS:
        for form in kind.SYNTAX:
            at = bind(form, w.words)
            if at is None:
                continue
            event = kind.read("", _WordFields(w, at, mission, sink), w.span())
            sink.check()
            return dataclasses.replace(event, name=event_name(event))
    sink.error("MC603", f"cannot read the event `{text}`", w.span(), hint=f"write one of {SYNTAX}")
    sink.check()
    raise AssertionError("unreachable")
