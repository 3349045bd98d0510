"""Fuzzing the event surfaces: command-line text, the JSON record and the mission file's
`events` give an event or diagnostics (or, for a record, MalformedRecord), never another
exception; what they read writes back the same."""

from __future__ import annotations

import dataclasses
import json
import re
from functools import cache
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from missionc.check.mission_file import load_mission_text
from missionc.diagnostics import MissionError
from missionc.ir.events import KINDS
from missionc.ir.events.record import MalformedRecord, event_from_record, event_record
from missionc.ir.events.text import event_name, parse_event
from missionc.ir.mission import Mission
from missionc.ir.span import NO_SPAN

FIXTURE = Path("fixtures/paper_mockup.yaml")
SETTINGS = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])

WORDS = [
    *(form.split()[0] for k in KINDS for form in k.SYNTAX),
    "fails",
    "at",
    "d1",
    "d2",
    "d9",
    "rs2",
    "s01_sw_03",
    "48",
    "48s",
    "s",
    "-3",
    ".5",
    "1e3",
    "land_here",
    "land_at_station",
    "",
    ",",
    "\t",
    "ü",
]


@cache
def _mission() -> Mission:
    return load_mission_text(FIXTURE.read_text(encoding="utf-8"), str(FIXTURE))


def _text_outcome(text: str) -> None:
    try:
        e = parse_event(text, _mission())
    except MissionError as exc:
        assert exc.diagnostics and {d.code for d in exc.diagnostics} <= {"MC603", "MC604"}
        for d in exc.diagnostics:
            assert d.span is not None and d.span.file == "--event" and d.hint
            assert 1 <= d.span.column <= max(len(text), 1) + 1
        return
    assert isinstance(e, KINDS) and e.name == event_name(e)
    assert re.fullmatch(r"[A-Za-z0-9_.-]+", e.name)
    back = event_from_record(json.loads(json.dumps(event_record(e))))
    assert back == dataclasses.replace(e, span=NO_SPAN)


@SETTINGS
@given(st.text(max_size=60))
def test_random_command_line_text(text: str) -> None:
    _text_outcome(text)


@SETTINGS
@given(st.lists(st.sampled_from(WORDS), max_size=7))
def test_command_line_word_salad(words: list[str]) -> None:
    _text_outcome(" ".join(words))


BY_KIND = ["drone_failure", "install_failure", "station_closed", "drone_delay"]
JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=8), inner),
    max_leaves=8,
)
GOOD = [
    event_record(e)
    for e in (
        parse_event("d1 fails at 48 land_here", _mission()),
        parse_event("install_failure s01_sw_03", _mission()),
        parse_event("station_closed rs2 60", _mission()),
        parse_event("drone_delay d2 30 10", _mission()),
    )
]


def _record_outcome(data: object) -> None:
    try:
        e = event_from_record(data)
    except MalformedRecord as exc:
        assert str(exc)
        return
    assert isinstance(e, KINDS)
    assert event_from_record(event_record(e)) == e


@SETTINGS
@given(JSON)
def test_random_json_records(data: object) -> None:
    _record_outcome(data)


@SETTINGS
@given(st.sampled_from(GOOD), st.data())
def test_mutated_records(good: dict[str, object], data: st.DataObject) -> None:
    record = dict(good)
    for _ in range(data.draw(st.integers(1, 3))):
        key = data.draw(st.sampled_from([*record, "extra"]))
        if data.draw(st.booleans()):
            record.pop(key, None)
        else:
            record[key] = data.draw(JSON | st.sampled_from([*BY_KIND, "land_here", 48.0, -1.0]))
    _record_outcome(record)


FIELDS = {
    "kind": st.sampled_from([*BY_KIND, "meteor"]),
    "drone": st.sampled_from(["d1", "d2", "d9", "[1]", "''"]),
    "target": st.sampled_from(["s01_sw_03", "nowhere", "1"]),
    "station": st.sampled_from(["rs1", "rs2", "rs9"]),
    "time": st.sampled_from(["48", "48 s", "1 min", "-1", "500", "2 kg", "null", "x"]),
    "delay": st.sampled_from(["10", "10 s", "-5", "x"]),
    "mode": st.sampled_from(["land_here", "land_at_station", "sideways"]),
}
SHAPES = st.lists(st.dictionaries(st.sampled_from(sorted(FIELDS)), st.just(None)), max_size=3)


@SETTINGS
@given(SHAPES, st.data())
def test_random_mission_file_events(shapes: list[dict[str, None]], data: st.DataObject) -> None:
    lines = []
    for i, shape in enumerate(shapes):
        fields = [f"name: e{i}", *(f"{k}: {data.draw(FIELDS[k])}" for k in sorted(shape))]
        lines.append("  - {" + ", ".join(fields) + "}\n")
    text = FIXTURE.read_text(encoding="utf-8")
    head, rest = text.split("events:\n", 1)
    events = "events:\n" + "".join(lines) if lines else "events: []\n"
    text = head + events + "\n" + rest.split("\n\n", 1)[1]
    try:
        m = load_mission_text(text, "fuzz.yaml")
    except MissionError as exc:
        assert exc.diagnostics and all(d.code.startswith("MC") for d in exc.diagnostics)
        return
    assert len(m.events) == len(shapes)
    for e in m.events:
        assert isinstance(e, KINDS)
        assert event_from_record(event_record(e)) == dataclasses.replace(e, span=NO_SPAN)


def test_a_record_with_a_time_that_is_not_finite_is_malformed() -> None:
    import pytest

    for bad in (float("nan"), float("inf")):
        with pytest.raises(MalformedRecord, match="not finite"):
            event_from_record({**GOOD[0], "time_s": bad})
