"""The assignment on the valid fixtures: plans hold by meaning; status and determinism."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from assign_check import check_plan

from missionc.assign import assign, milp_lp, plan_to_json
from missionc.check.mission_file import load_mission
from missionc.diagnostics import MissionError
from missionc.ir.mission import Box, DroneRole, Objective, ObjectiveKind
from missionc.ir.plan import SolveStatus

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def test_paper_mockup_optimal_and_reserve_idle() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    plan = assign(m)
    check_plan(m, plan)
    assert plan.status is SolveStatus.OPTIMAL
    assert plan.gap == 0.0
    assert plan.objective == pytest.approx(plan.makespan)
    for d in m.drones:
        if d.role is DroneRole.RESERVE:
            assert not plan.drone_plan(d.name).sorties


def test_paper_mockup_reserve_works_only_when_needed() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    short = dataclasses.replace(
        m,
        timing=dataclasses.replace(m.timing, horizon=100.0),
        objective=Objective(kind=ObjectiveKind.DISTANCE),
    )
    plan = assign(short)
    check_plan(short, plan)
    assert plan.drone_plan("d3").sorties, "the reserve must help when two drones cannot finish"


def test_paper_mockup_distance_optimal() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    m = dataclasses.replace(m, objective=Objective(kind=ObjectiveKind.DISTANCE))
    plan = assign(m)
    check_plan(m, plan)
    assert plan.status is SolveStatus.OPTIMAL


def test_line_1span_distance_proven_optimal() -> None:
    m = load_mission(FIXTURES / "line_1span.yaml")
    m = dataclasses.replace(
        m,
        objective=Objective(kind=ObjectiveKind.DISTANCE),
        timing=dataclasses.replace(m.timing, horizon=3600.0),
    )
    plan = assign(m, time_limit=60.0, gap=1e-6)
    check_plan(m, plan)
    # optimal over the candidate sorties; the mission's bound is weaker, never above it
    assert plan.objective == pytest.approx(plan.candidate_bound)
    assert 0.0 <= plan.bound <= plan.candidate_bound + 1e-6


def test_line_1span_as_written_fits_and_reports_its_gap() -> None:
    m = load_mission(FIXTURES / "line_1span.yaml")
    plan = assign(m, time_limit=10.0)
    check_plan(m, plan)
    assert 0.0 < plan.bound <= plan.objective
    assert plan.gap == pytest.approx((plan.objective - plan.bound) / plan.objective)


def test_same_mission_same_bytes() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    a = json.dumps(plan_to_json(assign(m)), sort_keys=True)
    b = json.dumps(plan_to_json(assign(m)), sort_keys=True)
    assert a == b


def test_mc301_says_by_how_much_and_who() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    short = dataclasses.replace(m, timing=dataclasses.replace(m.timing, horizon=90.0))
    with pytest.raises(MissionError) as err:
        assign(short)
    (diag,) = err.value.diagnostics
    assert diag.code == "MC301"
    assert "8 s too long" in diag.message
    # the drone that finishes last (the quickest plan has ties: any of them may be named)
    (last,) = [d.name for d in short.drones if f"drone `{d.name}` finishes last" in diag.message]
    assert diag.span == short.drone(last).span
    assert any("no plan can finish before" in n for n in (diag.message, *diag.notes))


def test_mc302_points_at_the_unreachable_target() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    far = dataclasses.replace(m.targets[3], box=Box((300.0, 0.0, 10.0), (300.6, 0.6, 10.6)))
    targets = (*m.targets[:3], far, *m.targets[4:])
    bad = dataclasses.replace(m, targets=targets)
    with pytest.raises(MissionError) as err:
        assign(bad)
    codes = [(d.code, d.span) for d in err.value.diagnostics]
    assert codes == [("MC302", far.span)]


def test_plan_json_is_canonical_and_milp_text_is_lp() -> None:
    m = load_mission(FIXTURES / "paper_mockup.yaml")
    doc = plan_to_json(assign(m))
    assert list(doc) == sorted(doc)
    assert doc["status"] == "optimal" and doc["objective_kind"] == "makespan"
    visits = [v for d in doc["drones"] for s in d["sorties"] for v in s["visits"]]
    assert sorted(v["target"] for v in visits) == sorted(t.name for t in m.targets)
    text = milp_lp(m)
    assert text.splitlines()[2] == "min " and "\nbinary\n" in text and text.endswith("end\n")
