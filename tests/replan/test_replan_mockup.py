"""Replanning on the paper's mock-up: a drone lost at the end of its first sortie, a drone
lost in flight (LAND_HERE), a failed installation, MC601 / MC602, artefacts, determinism."""

from __future__ import annotations

import dataclasses
import json
from functools import cache

import numpy as np
import pytest
from replan_cases import built

from missionc.diagnostics import MissionError
from missionc.ir.events import DroneFailure, FailureMode
from missionc.ir.mission import DroneRole, Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan import ReplanResult, parse_event, replan, replan_artefacts
from missionc.vehicle.primitives import sample


@cache
def lost_after_first_sortie() -> ReplanResult:
    m, p, tr = built()
    t = p.drone_plan("d1").sorties[0].land  # the end of d1's first sortie, from the plan
    event = dataclasses.replace(m.events[0], time=t)
    assert isinstance(event, DroneFailure) and event.drone == "d1"
    return replan(m, p, tr, event)


def _installed(plan: Plan, t: float) -> tuple[list[str], list[str]]:
    before = [v.target for _, _, v in plan.visits() if v.end <= t]
    after = [v.target for _, _, v in plan.visits() if v.end > t]
    return before, after


def _check_targets(m: Mission, r: ReplanResult) -> None:
    before, after = _installed(r.plan, r.time)
    assert not set(before) & set(after), "a target is installed before and after the event"
    assert len(before) + len(after) == len(set(before) | set(after)), "a target twice"
    assert set(before) | set(after) == {q.name for q in m.targets}, "a target is lost"


def _check_prefix(orig: Trajectory, new: Trajectory, k0: int) -> None:
    for d in orig.drones:
        a = np.asarray(d.positions[: k0 + 1])
        b = np.asarray(new.drone(d.drone).positions[: k0 + 1])
        assert np.allclose(a, b, atol=1e-6), f"the past of {d.drone} changed"


def test_lost_after_first_sortie_verifies_and_covers_every_target_once() -> None:
    m, p, tr = built()
    r = lost_after_first_sortie()
    assert r.verdict.satisfied and r.verdict.robustness >= m.safety.epsilon
    _check_targets(m, r)
    # d1 keeps only what it flew; its targets went to other drones
    d1 = r.plan.drone_plan("d1")
    assert [s.index for s in d1.sorties] == [0]
    left = {v.target for v in p.drone_plan("d1").sorties[1].visits}
    assert {q for q, _, _ in r.diff.reassigned} == left
    assert all(a == "d1" and b != "d1" for _, a, b in r.diff.reassigned)
    assert ("d1", 1) in r.diff.cancelled
    # the past is the original trajectory, and d2 (unaffected) is untouched
    _check_prefix(tr, r.trajectory, round(r.time / m.timing.period))
    assert r.plan.drone_plan("d2") == p.drone_plan("d2")
    assert r.trajectory.drone("d2") == tr.drone("d2")
    assert "d2" in r.diff.unchanged
    # new sorties start after the event and fit the horizon
    for d, k in r.diff.added:
        s = r.plan.drone_plan(d).sorties[k]
        assert s.takeoff >= r.time and s.land <= m.timing.horizon


def test_failed_drone_stays_in_its_station_after_the_event() -> None:
    m, _, _ = built()
    r = lost_after_first_sortie()
    t, pos, _, _ = sample(r.trajectory.drone("d1"), m.timing.period, m.timing.sample_period)
    box = m.station(r.plan.drone_plan("d1").final_station).box
    after = pos[t >= r.time]
    assert np.all(after >= np.asarray(box.lo) - 1e-6)
    assert np.all(after <= np.asarray(box.hi) + 1e-6)


def test_replan_artefacts_record_the_event_and_the_new_missions() -> None:
    r = lost_after_first_sortie()
    files = replan_artefacts(r, tool_version="test")
    doc = json.loads(files["replan.json"])
    assert doc["event"]["drone"] == "d1" and doc["verdict"]["satisfied"]
    new = {f"{d}/sortie-{k}.plan" for d, k in r.diff.added}
    assert new and new <= set(doc["upload"])
    assert "d1/sortie-0.plan" in doc["already_flown"]
    assert "trajectory.mcap" in files and "manifest.json" in files
    assert replan_artefacts(r, tool_version="test") == files


def test_replan_is_deterministic() -> None:
    m, p, tr = built()
    r = lost_after_first_sortie()
    again = replan(m, p, tr, r.event)
    assert again.plan == r.plan and again.trajectory.drones == r.trajectory.drones


def test_in_flight_failure_landing_here_verifies() -> None:
    m, p, tr = built()
    s = p.drone_plan("d1").sorties[1]
    t = (s.takeoff + s.visits[0].start) / 2  # on the way to its first target
    r = replan(m, p, tr, parse_event(f"d1 fails at {t:g} land_here", m))
    assert r.verdict.satisfied and r.verdict.robustness >= m.safety.epsilon
    _check_targets(m, r)
    site = r.mission.station("d1_landed").box
    assert r.plan.drone_plan("d1").final_station == "d1_landed"
    times, pos, _, _ = sample(r.trajectory.drone("d1"), m.timing.period, m.timing.sample_period)
    land = r.plan.drone_plan("d1").sorties[-1].land
    assert land <= m.timing.horizon and site.lo[2] == m.workspace.lo[2]
    after = pos[times >= land]
    assert after.size and np.all(after >= np.asarray(site.lo) - 1e-6)
    assert np.all(after <= np.asarray(site.hi) + 1e-6)


def test_install_failure_is_done_again() -> None:
    m, p, tr = built()
    first = p.drone_plan("d1").sorties[0].visits[0]
    r = replan(m, p, tr, parse_event(f"install_failure {first.target}", m))
    assert r.verdict.satisfied
    _check_targets(m, r)
    later = [v for _, _, v in r.plan.visits() if v.target == first.target]
    assert len(later) == 1 and later[0].start >= first.end


def test_mc601_when_the_fleet_cannot_absorb() -> None:
    m, p, tr = built()
    s = p.drone_plan("d1").sorties[1]
    t = (s.visits[0].end + s.visits[1].start) / 2  # too late for anybody to help
    with pytest.raises(MissionError) as err:
        replan(m, p, tr, parse_event(f"d1 fails at {t:g}", m))
    d = err.value.diagnostics[0]
    assert d.code == "MC601" and "remain" in d.message


def test_mc601_without_reserve_reports_the_partial_plan() -> None:
    m, p, tr = built()
    no_reserve = dataclasses.replace(
        m, drones=tuple(d for d in m.drones if d.role is not DroneRole.RESERVE)
    )
    traj = dataclasses.replace(tr, drones=tuple(d for d in tr.drones if d.drone != "d3"))
    ev = DroneFailure("d1_at_0", 0.0, "d1")
    with pytest.raises(MissionError) as err:
        replan(no_reserve, p, traj, ev)
    d = err.value.diagnostics[0]
    assert d.code == "MC601"
    assert any("best partial plan" in n for n in d.notes)


def test_mc602_after_the_drone_finished() -> None:
    m, p, tr = built()
    t = p.drone_plan("d1").finish + 1.0
    with pytest.raises(MissionError) as err:
        replan(m, p, tr, DroneFailure("late", t, "d1"))
    assert err.value.diagnostics[0].code == "MC602"


def test_failure_mode_default_is_land_at_station() -> None:
    m, _, _ = built()
    assert parse_event("d1 fails at 48", m).mode is FailureMode.LAND_AT_STATION


def test_drone_delay_retimes_the_rest_of_its_plan() -> None:
    m, p, tr = built()
    s1 = p.drone_plan("d2").sorties[1]
    t = p.drone_plan("d2").sorties[0].land + 2.0  # during d2's refill
    r = replan(m, p, tr, parse_event(f"drone_delay d2 {t:g} 6", m))
    assert r.verdict.satisfied
    _check_targets(m, r)
    new1 = r.plan.drone_plan("d2").sorties[1]
    assert new1.takeoff == s1.takeoff + 6 and new1.land == s1.land + 6
    assert r.plan.drone_plan("d1") == p.drone_plan("d1")
    _check_prefix(tr, r.trajectory, round(t // m.timing.period))


def test_drone_delay_past_the_horizon_hands_the_sortie_over() -> None:
    m, p, tr = built()
    t = p.drone_plan("d2").sorties[0].land + 2.0
    r = replan(m, p, tr, parse_event(f"drone_delay d2 {t:g} 20", m))
    assert r.verdict.satisfied
    _check_targets(m, r)
    assert ("d2", 1) in r.diff.cancelled
    assert {b for _, a, b in r.diff.reassigned} == {"d3"}


def test_summary_names_the_moves() -> None:
    r = lost_after_first_sortie()
    text = r.summary()
    assert "d1->d3" in text and "verified" in text and r.event.name in text


def test_replan_of_a_replan_keeps_the_lost_drone_out() -> None:
    m, _, _ = built()
    r = lost_after_first_sortie()
    assert r.lost == ("d1",)
    s = r.plan.drone_plan("d2").sorties[1]
    with pytest.raises(MissionError) as err:  # only d3 is left and it is busy until 105 s
        replan(
            r.mission,
            r.plan,
            r.trajectory,
            parse_event(f"d2 fails at {s.takeoff + 1:g}", m),
            unavailable=r.lost,
        )
    d = err.value.diagnostics[0]
    assert d.code == "MC601" and "d1" not in " ".join(d.notes)


def test_drone_lost_before_its_first_take_off_stays_on_its_pad() -> None:
    m, p, tr = built()
    r = replan(m, p, tr, parse_event("d1 fails at 0", m))
    assert r.verdict.satisfied and r.plan.drone_plan("d1").sorties == ()
    pad = np.asarray(m.drone("d1").pad)
    positions = np.asarray(r.trajectory.drone("d1").positions)
    assert np.abs(positions - pad).max() < 1e-6


def test_a_late_failure_that_cannot_land_within_the_horizon_is_mc601() -> None:
    from pathlib import Path

    from missionc.assign import assign
    from missionc.check.mission_file import load_mission_text
    from missionc.trajectory import optimise

    text = Path("fixtures/paper_mockup.yaml").read_text().replace("horizon: 2 min", "horizon: 107")
    m = load_mission_text(text, "paper_mockup_107.yaml")
    p = assign(m)
    assert p.makespan <= 107
    tr = optimise(m, p)
    with pytest.raises(MissionError) as err:
        replan(m, p, tr, parse_event("d2 fails at 95 land_here", m))
    d = err.value.diagnostics[0]
    assert d.code == "MC601" and "to land" in d.message and "107" in d.message
