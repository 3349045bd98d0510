"""A station closes: drones flying to it land elsewhere, drones in it stay, later sorties that
would use it are reassigned (paper_mockup: rs1 hosts d1, rs2 hosts d2 and the reserve d3)."""

from __future__ import annotations

import pytest
from replan_cases import built

from missionc.diagnostics import MissionError
from missionc.ir.plan import Plan
from missionc.replan import parse_event, replan
from missionc.replan.reassign import without_stations


def assert_closed_after(plan: Plan, station: str, t: float) -> None:
    for dp in plan.drones:
        for s in dp.sorties:
            if s.takeoff >= t:
                assert station != s.start_station, (dp.drone, s.index)
            if s.land > t:
                assert station != s.end_station, (dp.drone, s.index)


def assert_all_installed_once(before: Plan, after: Plan) -> None:
    want = sorted(v.target for _, _, v in before.visits())
    assert sorted(v.target for _, _, v in after.visits()) == want


def test_drone_in_flight_lands_in_the_other_station() -> None:
    m, p, tr = built()
    s1 = p.drone_plan("d1").sorties[1]  # rs1 -> rs1, in flight at 60 s with both installs ahead
    assert s1.takeoff < 60 < s1.visits[0].start
    r = replan(m, p, tr, parse_event("station_closed rs1 60", m))
    assert r.verdict.satisfied and r.verdict.robustness >= m.safety.epsilon
    assert_closed_after(r.plan, "rs1", 60)
    assert_all_installed_once(p, r.plan)
    cut = r.plan.drone_plan("d1").sorties[1]
    assert cut.end_station == "rs2" and cut.visits == s1.visits  # installs kept, lands at rs2
    assert [(d, i) for d, i, _, _ in r.diff.retimed] == [("d1", 1)]
    assert not r.diff.reassigned and not r.diff.cancelled
    assert r.plan.drone_plan("d2") == p.drone_plan("d2")


def test_later_sorties_from_the_closed_station_are_reassigned() -> None:
    m, p, tr = built()
    r = replan(m, p, tr, parse_event("station_closed rs1 30", m))
    assert r.verdict.satisfied
    assert_closed_after(r.plan, "rs1", 30)
    assert_all_installed_once(p, r.plan)
    gone = {v.target for v in p.drone_plan("d1").sorties[1].visits}
    assert {q for q, _, _ in r.diff.reassigned} == gone
    assert ("d1", 1) in r.diff.cancelled
    assert r.plan.drone_plan("d1").sorties[0].end_station == "rs2"


def test_drones_on_the_ground_in_a_closed_station_stay_there() -> None:
    m, p, tr = built()
    # at 52 s d2 has landed in rs2 (its second sortie not yet started) and d3 waits there:
    # only d1 can fly, and it cannot add d2's sortie within the horizon
    with pytest.raises(MissionError) as err:
        replan(m, p, tr, parse_event("station_closed rs2 52", m))
    d = err.value.diagnostics[0]
    assert d.code == "MC601"
    assert "2 of 2" in d.message
    notes = " ".join(d.notes)
    assert "d1 (ready" in notes and "d2 (" not in notes and "d3 (" not in notes


def test_closing_after_the_last_use_is_mc602() -> None:
    m, p, tr = built()
    last = max(s.land for dp in p.drones for s in dp.sorties)
    with pytest.raises(MissionError) as err:
        replan(m, p, tr, parse_event(f"station_closed rs1 {last:g}", m))
    assert err.value.diagnostics[0].code == "MC602"


def test_without_stations_moves_starts_and_homes_to_the_nearest_open_station() -> None:
    m, _, _ = built()
    m2 = without_stations(m, ["rs1"])
    assert [s.name for s in m2.stations] == ["rs2"]
    assert {d.start for d in m2.drones} == {"rs2"} and {d.home for d in m2.drones} == {"rs2"}
    assert without_stations(m, ()) is m


@pytest.mark.parametrize("t", [60.0, 76.0])  # before the first install; in the middle of it
def test_a_redirected_flight_says_how_to_resume_it(t: float) -> None:
    import json

    from missionc import __version__
    from missionc.replan import replan_artefacts

    m, p, tr = built()
    r = replan(m, p, tr, parse_event(f"station_closed rs1 {t:g}", m))
    files = replan_artefacts(r, tool_version=__version__)
    doc = json.loads(files["replan.json"])
    [d1] = [x for x in doc["in_flight"] if x["drone"] == "d1"]
    assert d1["action"] == "upload" and "d1/sortie-1.waypoints" in d1["files"]
    resume = d1["resume"]
    visits = r.plan.drone_plan("d1").sorties[1].visits
    hold = [v for v in visits if v.start <= t < v.end]
    assert resume["after"] == (hold[0].end if hold else t)
    rows = [line.split("\t") for line in files["d1/sortie-1.waypoints"].decode().splitlines()[1:]]
    assert int(rows[resume["seq"]][0]) == resume["seq"]
    releases = sum(1 for row in rows[resume["seq"] :] if row[3] == "211")  # DO_GRIPPER
    assert releases == sum(1 for v in visits if v.start >= resume["after"])
    # the drones whose flight did not change keep flying their mission
    assert all(x["action"] == "keep" for x in doc["in_flight"] if x["drone"] != "d1")


def test_the_replan_log_shows_the_event() -> None:
    import io

    from mcap.reader import make_reader

    from missionc import __version__
    from missionc.replan import replan_artefacts

    m, p, tr = built()
    r = replan(m, p, tr, parse_event("station_closed rs1 60", m))
    files = replan_artefacts(r, tool_version=__version__)
    reader = make_reader(io.BytesIO(files["trajectory.mcap"]))
    logs = [
        (msg.log_time, msg.data.decode())
        for _, ch, msg in reader.iter_messages(topics=["/events"])
        if b'"replan"' in msg.data
    ]
    assert logs and all(t == 60 * 10**9 for t, _ in logs)
    assert any("station_closed" in text for _, text in logs)
    meta = {
        m.name: m.metadata
        for m in make_reader(io.BytesIO(files["trajectory.mcap"])).iter_metadata()
    }
    assert meta["missionc.replan"]["kind"] == "station_closed"
    assert meta["missionc.replan"]["subject"] == "rs1"
