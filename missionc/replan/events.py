"""Events written on the command line: text → Event IR.

Syntax (words separated by spaces; a time is seconds on the mission clock, `48`, `48s` or
`48 s`; names are those of the mission file):

    <drone> fails at <time> [land_here | land_at_station]
    drone_failure <drone> <time> [land_here | land_at_station]
    install_failure <target> [<time>]          (default time: the end of its hold)
    station_closed <station> <time>
    drone_delay <drone> <time> <delay>

The failure mode defaults to land_at_station. Errors: MC603 (the text does not match the
syntax), MC604 (a name the mission does not define).
"""

from __future__ import annotations

import re

from missionc.diagnostics import DiagnosticSink, did_you_mean
from missionc.ir.mission import Event, EventKind, FailureMode, Mission

SYNTAX = (
    "`<drone> fails at <t> [land_here|land_at_station]`, "
    "`drone_failure <drone> <t> [mode]`, `install_failure <target> [<t>]`, "
    "`station_closed <station> <t>`, `drone_delay <drone> <t> <delay>`"
)

_NUM = re.compile(r"^(\d+(?:\.\d*)?|\.\d+)(?:s)?$")


def _words(text: str) -> list[str]:
    # join "48 s" into "48s"
    out: list[str] = []
    for w in text.replace(",", " ").split():
        if w == "s" and out and _NUM.match(out[-1]):
            out[-1] += "s"
        else:
            out.append(w)
    return out


def _time(word: str, what: str, sink: DiagnosticSink) -> float:
    m = _NUM.match(word)
    if m is None:
        sink.error("MC603", f"{what} must be a number of seconds, got `{word}`", hint=SYNTAX)
        return 0.0
    return float(m.group(1))


def _name(kind: str, word: str, names: list[str], sink: DiagnosticSink) -> str:
    if word not in names:
        guess = did_you_mean(word, names)
        sink.error(
            "MC604",
            f"the mission has no {kind} `{word}`",
            hint=guess or f"{kind}s: {', '.join(names)}",
        )
    return word


def _mode(word: str | None, sink: DiagnosticSink) -> FailureMode:
    if word is None:
        return FailureMode.LAND_AT_STATION
    for m in FailureMode:
        if word == m.value:
            return m
    sink.error("MC603", f"unknown failure mode `{word}`", hint="land_here or land_at_station")
    return FailureMode.LAND_AT_STATION


def event_name(e: Event) -> str:
    """A file-name-safe name for a command-line event."""
    subject = e.drone or e.target or e.station or "fleet"
    when = f"-{e.time:g}s" if e.time >= 0 else ""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", f"{e.kind.value}-{subject}{when}")


def parse_event(text: str, mission: Mission) -> Event:
    """One command-line event (syntax in the module docstring) → Event. Raises MissionError
    (MC603, MC604)."""
    sink = DiagnosticSink()
    w = _words(text)
    drones = [d.name for d in mission.drones]
    kinds = {k.value: k for k in EventKind}
    event: Event | None = None
    if len(w) in (4, 5) and w[1] == "fails" and w[2] == "at":
        d = _name("drone", w[0], drones, sink)
        t = _time(w[3], "the failure time", sink)
        mode = _mode(w[4] if len(w) == 5 else None, sink)
        event = Event("", EventKind.DRONE_FAILURE, t, drone=d, mode=mode)
    elif w and w[0] in kinds:
        kind = kinds[w[0]]
        args = w[1:]
        if kind is EventKind.DRONE_FAILURE and len(args) in (2, 3):
            d = _name("drone", args[0], drones, sink)
            t = _time(args[1], "the failure time", sink)
            mode = _mode(args[2] if len(args) == 3 else None, sink)
            event = Event("", kind, t, drone=d, mode=mode)
        elif kind is EventKind.INSTALL_FAILURE and len(args) in (1, 2):
            q = _name("target", args[0], [x.name for x in mission.targets], sink)
            t = _time(args[1], "the time", sink) if len(args) == 2 else -1.0
            event = Event("", kind, t, target=q)
        elif kind is EventKind.STATION_CLOSED and len(args) == 2:
            s = _name("station", args[0], [x.name for x in mission.stations], sink)
            event = Event("", kind, _time(args[1], "the closing time", sink), station=s)
        elif kind is EventKind.DRONE_DELAY and len(args) == 3:
            d = _name("drone", args[0], drones, sink)
            t = _time(args[1], "the time", sink)
            event = Event("", kind, t, drone=d, delay=_time(args[2], "the delay", sink))
    if event is None:
        sink.error("MC603", f"cannot read the event `{text}`", hint=f"write one of {SYNTAX}")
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
    )
