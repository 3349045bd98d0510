"""Events written on the command line: text → Event IR.

Syntax (words separated by spaces; a time is seconds on the mission clock, `48`, `48s` or
`48 s`; names are those of the mission file):

    <drone> fails at <time> [land_here | land_at_station]
    drone_failure <drone> <time> [land_here | land_at_station]
    install_failure <target> [<time>]          (default time: the end of its hold)
    station_closed <station> <time>
    drone_delay <drone> <time> <delay>

The failure mode defaults to land_at_station. Errors: MC603 (the text does not match the
syntax), MC604 (a name the mission does not define), located in the pseudo-file `--event`
(line 1, the column of the word), which the command line shows with the text and a caret.
"""

from __future__ import annotations

import re

from missionc.diagnostics import DiagnosticSink, did_you_mean
from missionc.ir.mission import Event, EventKind, FailureMode, Mission
from missionc.ir.span import Span

SYNTAX = (
    "`<drone> fails at <t> [land_here|land_at_station]`, "
    "`drone_failure <drone> <t> [mode]`, `install_failure <target> [<t>]`, "
    "`station_closed <station> <t>`, `drone_delay <drone> <t> <delay>`"
)

_NUM = re.compile(r"^(\d+(?:\.\d*)?|\.\d+)(?:s)?$")

ORIGIN = "--event"
"""The file name of a command-line event's spans (`--event:1:COL`)."""


class _Words:
    """The words of an event text, each with its 1-based column (`48 s` is one word)."""

    def __init__(self, text: str, origin: str) -> None:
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


def _time(w: _Words, i: int, what: str, sink: DiagnosticSink) -> float:
    m = _NUM.match(w.words[i])
    if m is None:
        sink.error(
            "MC603",
            f"{what} must be a number of seconds, got `{w.words[i]}`",
            w.span(i),
            hint=SYNTAX,
        )
        return 0.0
    return float(m.group(1))


def _name(kind: str, w: _Words, i: int, names: list[str], sink: DiagnosticSink) -> str:
    word = w.words[i]
    if word not in names:
        guess = did_you_mean(word, names)
        sink.error(
            "MC604",
            f"the mission has no {kind} `{word}`",
            w.span(i),
            hint=guess or f"{kind}s: {', '.join(names)}",
        )
    return word


def _mode(w: _Words, i: int | None, sink: DiagnosticSink) -> FailureMode:
    if i is None:
        return FailureMode.LAND_AT_STATION
    for m in FailureMode:
        if w.words[i] == m.value:
            return m
    sink.error(
        "MC603",
        f"unknown failure mode `{w.words[i]}`",
        w.span(i),
        hint="land_here or land_at_station",
    )
    return FailureMode.LAND_AT_STATION


def event_name(e: Event) -> str:
    """A file-name-safe name for a command-line event: kind, subject, time, and what else
    tells two events apart (a `land_here` failure, a delay's length), e.g.
    `drone_failure-d1-40s-land_here`, `drone_delay-d2-30s-by10s`."""
    subject = e.drone or e.target or e.station or "fleet"
    when = f"-{e.time:g}s" if e.time >= 0 else ""
    extra = ""
    if e.kind is EventKind.DRONE_FAILURE and e.mode is FailureMode.LAND_HERE:
        extra = f"-{e.mode.value}"
    elif e.kind is EventKind.DRONE_DELAY:
        extra = f"-by{e.delay:g}s"
    return re.sub(r"[^A-Za-z0-9_.-]", "_", f"{e.kind.value}-{subject}{when}{extra}")


def parse_event(text: str, mission: Mission, *, origin: str = ORIGIN) -> Event:
    """One command-line event (syntax in the module docstring) → Event, its span in the
    pseudo-file `origin` (line 1, the columns of the text). Raises MissionError (MC603,
    MC604) pointing at the word at fault."""
    sink = DiagnosticSink()
    w = _Words(text, origin)
    n = len(w.words)
    drones = [d.name for d in mission.drones]
    kinds = {k.value: k for k in EventKind}
    event: Event | None = None
    if n in (4, 5) and w.words[1] == "fails" and w.words[2] == "at":
        d = _name("drone", w, 0, drones, sink)
        t = _time(w, 3, "the failure time", sink)
        mode = _mode(w, 4 if n == 5 else None, sink)
        event = Event("", EventKind.DRONE_FAILURE, t, drone=d, mode=mode)
    elif n and w.words[0] in kinds:
        kind = kinds[w.words[0]]
        if kind is EventKind.DRONE_FAILURE and n in (3, 4):
            d = _name("drone", w, 1, drones, sink)
            t = _time(w, 2, "the failure time", sink)
            mode = _mode(w, 3 if n == 4 else None, sink)
            event = Event("", kind, t, drone=d, mode=mode)
        elif kind is EventKind.INSTALL_FAILURE and n in (2, 3):
            q = _name("target", w, 1, [x.name for x in mission.targets], sink)
            t = _time(w, 2, "the time", sink) if n == 3 else -1.0
            event = Event("", kind, t, target=q)
        elif kind is EventKind.STATION_CLOSED and n == 3:
            st = _name("station", w, 1, [x.name for x in mission.stations], sink)
            event = Event("", kind, _time(w, 2, "the closing time", sink), station=st)
        elif kind is EventKind.DRONE_DELAY and n == 4:
            d = _name("drone", w, 1, drones, sink)
            t = _time(w, 2, "the time", sink)
            event = Event("", kind, t, drone=d, delay=_time(w, 3, "the delay", sink))
    if event is None:
        sink.error(
            "MC603", f"cannot read the event `{text}`", w.span(), hint=f"write one of {SYNTAX}"
        )
    sink.check()
    assert event is not None
    return Event(
        event_name(event),
        event.kind,
        event.time,
        drone=event.drone,
        target=event.target,
        station=event.station,
        delay=event.delay,
        mode=event.mode,
        span=w.span(),
    )
