"""Event kinds: one dataclass per kind, read the same from the mission file, the command
line and its JSON record; every kind has its schema entries (mission file and manifest)."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Any

import pytest

from missionc.check.mission_file import load_mission_text
from missionc.diagnostics import MissionError
from missionc.ir.events import (
    BY_NAME,
    KINDS,
    DroneDelay,
    DroneFailure,
    Event,
    FailureMode,
    InstallFailure,
    StationClosed,
    kind_name,
    subject,
)
from missionc.ir.events.record import event_from_record, event_record
from missionc.ir.events.text import event_name, parse_event
from missionc.ir.span import NO_SPAN
from missionc.syntax.schema import load_schema

FIXTURE = Path("fixtures/paper_mockup.yaml")

# (mission-file fields, command-line text, the event both give)
CASES: list[tuple[str, str, Event]] = [
    (
        "kind: drone_failure, drone: d1, time: 48 s, mode: land_here",
        "d1 fails at 48 land_here",
        DroneFailure("", 48.0, "d1", FailureMode.LAND_HERE),
    ),
    (
        "kind: drone_failure, drone: d2, time: 30",
        "drone_failure d2 30",
        DroneFailure("", 30.0, "d2"),
    ),
    (
        "kind: install_failure, target: s01_sw_03",
        "install_failure s01_sw_03",
        InstallFailure("", "s01_sw_03"),
    ),
    (
        "kind: install_failure, target: s01_sw_03, time: 1 min",
        "install_failure s01_sw_03 60",
        InstallFailure("", "s01_sw_03", 60.0),
    ),
    (
        "kind: station_closed, station: rs2, time: 60",
        "station_closed rs2 60 s",
        StationClosed("", 60.0, "rs2"),
    ),
    (
        "kind: drone_delay, drone: d2, time: 30, delay: 10 s",
        "drone_delay d2 30 10",
        DroneDelay("", 30.0, "d2", 10.0),
    ),
]


def _with_events(*lines: str) -> str:
    text = FIXTURE.read_text(encoding="utf-8")
    head, rest = text.split("events:\n", 1)
    tail = rest.split("\n\n", 1)[1]
    body = "".join(f"  - {{name: e{i}, {line}}}\n" for i, line in enumerate(lines))
    return f"{head}events:\n{body}\n{tail}"


def _bare(e: Event) -> Event:
    return dataclasses.replace(e, name="", span=NO_SPAN)


def test_every_kind_is_registered_once_by_its_name() -> None:
    assert [kind_name(k) for k in KINDS] == list(BY_NAME)
    assert set(BY_NAME) == {"drone_failure", "install_failure", "station_closed", "drone_delay"}
    surfaces = {"__init__", "fields", "text", "record"}
    modules = {p.stem for p in Path("missionc/ir/events").glob("*.py")} - surfaces
    assert modules == set(BY_NAME)  # a kind's module that is not in KINDS is never read
    for k in KINDS:
        assert k.__module__ == f"missionc.ir.events.{kind_name(k)}"
        assert k.SYNTAX and all(isinstance(form, str) for form in k.SYNTAX)


class _Keys:
    """A FieldReader that notes the keys a kind reads, and which it needs."""

    def __init__(self) -> None:
        self.keys: dict[str, bool] = {}

    def ref(self, pool: str, key: str | None = None) -> str:
        self.keys[key or pool] = True
        return "x"

    def instant(self, key: str) -> float:
        self.keys[key] = True
        return 1.0

    def optional_instant(self, key: str) -> float | None:
        self.keys[key] = False
        return None

    def duration(self, key: str) -> float:
        self.keys[key] = True
        return 1.0

    def choice(self, key: str, default: Any) -> Any:
        self.keys[key] = False
        return default


def test_every_kind_reads_the_fields_its_schema_entry_lists() -> None:
    schema = load_schema()["$defs"]
    for k, cls in BY_NAME.items():
        keys = _Keys()
        cls.read("e", keys)
        entry = schema[f"event_{k}"]
        assert set(entry["properties"]) == {"name", "kind", *keys.keys}, k
        assert set(entry["required"]) == {"name", "kind", *(x for x, y in keys.keys.items() if y)}
        for form in cls.SYNTAX:  # every <key> of a form is a field the kind reads
            assert {t.strip("[]<>") for t in form.split() if "<" in t} <= set(keys.keys), form


def test_the_mission_file_the_command_line_and_the_record_agree() -> None:
    m = load_mission_text(_with_events(*(fields for fields, _, _ in CASES)), "m.yaml")
    for (_, text, want), from_file in zip(CASES, m.events, strict=True):
        from_text = parse_event(text, m)
        assert _bare(from_file) == _bare(from_text) == want, text
        assert from_file.span.file == "m.yaml" and from_text.span.file == "--event"
        assert event_from_record(event_record(from_file)) == dataclasses.replace(
            from_file, span=NO_SPAN
        )
        assert event_name(from_text) == from_text.name
        assert subject(want) in event_name(want)


def test_every_record_has_the_manifest_layout() -> None:
    schema = load_schema("manifest.schema.json")["$defs"]["event"]
    assert schema["properties"]["kind"]["enum"] == list(BY_NAME)
    for _, _, e in CASES:
        record = event_record(e)
        assert set(record) == set(schema["properties"]) == set(schema["required"])
        assert record["kind"] in schema["properties"]["kind"]["enum"]


def test_every_kind_has_its_schema_entry() -> None:
    schema = load_schema()
    items = schema["properties"]["events"]["items"]
    assert items["properties"]["kind"]["enum"] == list(BY_NAME)
    branches = {b["if"]["properties"]["kind"]["const"]: b["then"]["$ref"] for b in items["allOf"]}
    assert branches == {k: f"#/$defs/event_{k}" for k in BY_NAME}
    for k in BY_NAME:
        entry = schema["$defs"][f"event_{k}"]
        assert entry["additionalProperties"] is False
        assert entry["properties"]["kind"]["const"] == k


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ("kind: drone_failure, drone: d1, time: 10, delay: 5", "unknown field `delay`"),
        ("kind: station_closed, station: rs2, time: 10, drone: d1", "unknown field `drone`"),
        ("kind: drone_delay, drone: d1, time: 10", "missing field `delay`"),
        ("kind: install_failure", "missing field `target`"),
    ],
)
def test_a_field_the_kind_does_not_take_or_needs_is_mc102(fields: str, message: str) -> None:
    with pytest.raises(MissionError) as err:
        load_mission_text(_with_events(fields), "m.yaml")
    [d] = err.value.diagnostics
    assert d.code == "MC102" and message in d.message and d.span is not None
    assert d.span.line == _with_events(fields).splitlines().index(f"  - {{name: e0, {fields}}}") + 1


@pytest.mark.parametrize(
    ("fields", "code"),
    [
        ("kind: drone_failure, drone: d7, time: 10", "MC201"),
        ("kind: station_closed, station: rs9, time: 10", "MC201"),
        ("kind: install_failure, target: nowhere", "MC201"),
        ("kind: drone_delay, drone: d1, time: 500, delay: 5", "MC208"),
        ("kind: install_failure, target: s01_sw_03, time: 500", "MC208"),
        ("kind: drone_delay, drone: d1, time: 10, delay: -5 s", "MC214"),
    ],
)
def test_a_name_or_time_the_mission_has_not_is_an_error(fields: str, code: str) -> None:
    with pytest.raises(MissionError) as err:
        load_mission_text(_with_events(fields), "m.yaml")
    assert [d.code for d in err.value.diagnostics] == [code]


def test_every_kind_has_its_page_and_every_page_a_kind() -> None:
    from click.testing import CliRunner

    from missionc.cli import main
    from missionc.ir.events import explain_page

    pages = {p.stem for p in Path("missionc/explain/events").glob("*.md")}
    assert pages == set(BY_NAME)
    listing = CliRunner().invoke(main, ["explain"]).output
    m = load_mission_text(FIXTURE.read_text(encoding="utf-8"), "m.yaml")
    for k, cls in BY_NAME.items():
        page = explain_page(k)
        assert page is not None and page.startswith(f"# {k}: "), k
        examples = re.findall(r'--event "([^"]+)"', page)
        assert examples and all(isinstance(parse_event(x, m), cls) for x in examples), k
        [fields] = re.findall(r"  - \{name: \w+, (kind: [^}]*)\}\n", page)
        [event] = load_mission_text(_with_events(fields), "m.yaml").events
        assert isinstance(event, cls), k
        r = CliRunner().invoke(main, ["explain", k])
        assert r.exit_code == 0 and r.output.startswith(f"# {k}: ")
        assert page.splitlines()[0][2:] in listing
    assert explain_page("meteor") is None


def test_every_kind_has_a_handler_of_its_own_module() -> None:
    from missionc.replan.handlers import HANDLERS

    assert list(HANDLERS) == list(KINDS)
    for k, h in HANDLERS.items():
        assert h.apply.__module__ == f"missionc.replan.handlers.{kind_name(k)}"
        assert Path(f"missionc/replan/handlers/{kind_name(k)}.py").is_file()


def test_the_hint_shows_every_form_with_its_choices() -> None:
    from missionc.ir.events.text import SYNTAX, forms

    assert forms(DroneFailure) == [
        "<drone> fails at <time> [land_here|land_at_station]",
        "drone_failure <drone> <time> [land_here|land_at_station]",
    ]
    assert all(f"`{form}`" in SYNTAX for k in KINDS for form in forms(k))
