"""Command-line events, explanation pages of the MC6xx codes, and the contingency table."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest
from replan_cases import built

from missionc.diagnostics import MissionError, explain
from missionc.ir.events import DroneDelay, DroneFailure, FailureMode, InstallFailure, StationClosed
from missionc.ir.mission import DroneRole
from missionc.replan import ContingencyMode, contingencies, parse_event, replan


def test_parse_event_forms() -> None:
    m, _, _ = built()
    e = parse_event("d1 fails at 48", m)
    assert isinstance(e, DroneFailure)
    assert (e.kind, e.drone, e.time, e.mode) == (
        "drone_failure",
        "d1",
        48.0,
        FailureMode.LAND_AT_STATION,
    )
    e = parse_event("drone_failure d2 30.5 s land_here", m)
    assert isinstance(e, DroneFailure)
    assert (e.drone, e.time, e.mode) == ("d2", 30.5, FailureMode.LAND_HERE)
    e = parse_event("install_failure s01_sw_03", m)
    assert isinstance(e, InstallFailure)
    assert (e.kind, e.target, e.time) == ("install_failure", "s01_sw_03", None)
    e = parse_event("install_failure s01_sw_03 70", m)
    assert isinstance(e, InstallFailure) and e.time == 70.0
    e = parse_event("station_closed rs2 60s", m)
    assert isinstance(e, StationClosed)
    assert (e.kind, e.station, e.time) == ("station_closed", "rs2", 60.0)
    e = parse_event("drone_delay d2 30 10", m)
    assert isinstance(e, DroneDelay)
    assert (e.kind, e.drone, e.time, e.delay) == ("drone_delay", "d2", 30.0, 10.0)
    assert re.fullmatch(r"[A-Za-z0-9_.-]+", e.name)


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("d9 fails at 48", "MC604"),
        ("drone_failure d1 soon", "MC603"),
        ("d1 fails at 48 explode", "MC603"),
        ("install_failure nowhere", "MC604"),
        ("station_closed rs9 10", "MC604"),
        ("d1 dies", "MC603"),
        ("drone_delay d2 30", "MC603"),
    ],
)
def test_parse_event_errors(text: str, code: str) -> None:
    m, _, _ = built()
    with pytest.raises(MissionError) as err:
        parse_event(text, m)
    assert err.value.diagnostics[0].code == code


def test_every_replan_code_has_a_page() -> None:
    files = [*Path("missionc/replan").rglob("*.py"), *Path("missionc/ir/events").glob("*.py")]
    src = "".join(p.read_text() for p in files)
    codes = sorted(set(re.findall(r'"(MC6\d\d)"', src)))
    assert codes, "no MC6xx code found"
    for code in codes:
        page = explain(code)
        assert page is not None and page.startswith(f"# {code}: "), code


def test_mission_file_event_in_flight_home_keeps_the_landing() -> None:
    m, p, tr = built()
    ev = m.events[0]  # d1 at 48 s: on its way home after its last install of sortie 0
    s0 = p.drone_plan("d1").sorties[0]
    assert s0.visits[-1].end <= ev.time < s0.land
    r = replan(m, p, tr, ev)
    assert r.verdict.satisfied
    assert r.plan.drone_plan("d1").sorties[0].land == s0.land
    assert r.diff.retimed == ()


def test_contingency_table_of_the_mockup_replans_every_loss() -> None:
    m, p, tr = built()
    tab, files = contingencies(m, p, tr)
    n_sorties = sum(len(dp.sorties) for dp in p.drones)
    assert len(tab.rows) == n_sorties and tab.mode is ContingencyMode.REPLAN
    assert tab.all_absorbed  # the reserve d3 covers every single loss at a boundary
    for row in tab.rows:
        assert row.outcome == "verified" and row.folder is not None
        assert row.robustness is not None and row.robustness >= m.safety.epsilon
        assert row.finish <= m.timing.horizon and row.takers
        doc = json.loads(files[f"{row.folder}/replan.json"])
        assert doc["verdict"]["satisfied"] and doc["event"]["drone"] == row.drone
        assert any(f.startswith(f"{row.folder}/") and f.endswith(".plan") for f in files)
    doc = json.loads(json.dumps(tab.to_json()))
    assert doc["all_absorbed"] is True and len(doc["rows"]) == n_sorties
    assert "d1" in tab.text() and "sortie 1" in tab.text()


def test_contingencies_in_processes_equal_in_process() -> None:
    m, p, tr = built()
    one, files_one = contingencies(m, p, tr, mode=ContingencyMode.ASSIGN)
    two, files_two = contingencies(m, p, tr, mode=ContingencyMode.ASSIGN, jobs=2)
    assert one.to_json() == two.to_json() and files_one == files_two == {}
    assert all(r.outcome == "assignment only" for r in one.rows)


def test_contingency_table_without_reserve_reports_losses() -> None:
    m, p, tr = built()
    no_reserve = dataclasses.replace(
        m, drones=tuple(d for d in m.drones if d.role is not DroneRole.RESERVE)
    )
    traj = dataclasses.replace(tr, drones=tuple(d for d in tr.drones if d.drone != "d3"))
    tab, files = contingencies(no_reserve, p, traj)
    first = [r for r in tab.rows if r.before_sortie == 0]
    assert first and all(not r.absorbed and r.remaining > 0 for r in first)
    assert all(r.outcome == "MC601" and r.folder is None for r in first)
    assert not any(
        f.startswith(("contingencies/d1_lost_before_0/", "contingencies/d2_lost_before_0/"))
        for f in files
    )
    assert "remain" in tab.text()


def test_command_line_event_errors_point_at_the_word() -> None:
    m, _, _ = built()
    with pytest.raises(MissionError) as err:
        parse_event("d1 fails at soon", m)
    d = err.value.diagnostics[0]
    assert d.code == "MC603" and d.span is not None
    assert (d.span.file, d.span.line, d.span.column, d.span.end_column) == ("--event", 1, 13, 17)
    with pytest.raises(MissionError) as err:
        parse_event("station_closed rs9 10 s", m)
    d = err.value.diagnostics[0]
    assert d.code == "MC604" and d.span is not None and d.span.column == 16
    e = parse_event("drone_delay d2 30 s 10", m)
    assert (e.time, e.delay, e.span.file, e.span.end_column) == (30.0, 10.0, "--event", 23)


def test_event_names_tell_modes_and_delays_apart() -> None:
    m, _, _ = built()
    names = {
        parse_event(t, m).name
        for t in ("d1 fails at 40", "d1 fails at 40 land_here", "drone_delay d1 40 5")
    }
    names.add(parse_event("drone_delay d1 40 9", m).name)
    assert names == {
        "drone_failure-d1-40s",
        "drone_failure-d1-40s-land_here",
        "drone_delay-d1-40s-by5s",
        "drone_delay-d1-40s-by9s",
    }
