"""The assignment on an ordinary line that is not a fixture: a bend, two shield wires,
stations on both sides, mixed capacities and a reserve; a proof when no plan fits; the same
plan on a busy machine."""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
import subprocess
import sys
from pathlib import Path

import pytest
from assign_check import check_plan

from missionc.assign import assign
from missionc.assign.bounds import degree_bound, single_sortie
from missionc.assign.incumbent import fleet, heuristic, makespan
from missionc.assign.trips import geometry
from missionc.check.mission_file import load_mission
from missionc.diagnostics import MissionError
from missionc.ir.mission import DroneRole, Mission, Objective, ObjectiveKind
from missionc.ir.plan import Plan

DATA = Path(__file__).resolve().parent / "data"
LINE = DATA / "two_wire_bend.yaml"
SMALL = DATA / "one_span_two_wire.yaml"
"""One straight span, two shield wires, two stations, three drones (generated)."""


def _objective(m: Mission, kind: ObjectiveKind) -> Mission:
    return dataclasses.replace(m, objective=Objective(kind=kind))


@pytest.fixture(scope="module")
def plans() -> dict[ObjectiveKind, Plan]:
    m = load_mission(LINE)
    return {k: assign(_objective(m, k)) for k in ObjectiveKind}


@pytest.mark.parametrize("kind", [ObjectiveKind.MAKESPAN, ObjectiveKind.DISTANCE])
def test_two_wire_bent_line_gets_a_plan_within_its_binding_horizon(
    kind: ObjectiveKind, plans: dict[ObjectiveKind, Plan]
) -> None:
    m = _objective(load_mission(LINE), kind)
    plan = plans[kind]
    check_plan(m, plan)
    assert plan.makespan <= m.timing.horizon
    assert 0.0 < plan.bound <= plan.candidate_bound <= plan.objective + 1e-6
    reserve = next(d for d in m.drones if d.role is DroneRole.RESERVE)
    assert not plan.drone_plan(reserve.name).sorties, "the active drones can finish alone"
    if kind is ObjectiveKind.MAKESPAN:
        assert plan.objective == pytest.approx(plan.makespan)
        # every drone works: no drone idles while another flies on (the 20-min case)
        active = [p for p in plan.drones if m.drone(p.drone).role is DroneRole.ACTIVE]
        assert all(p.sorties for p in active)


@pytest.mark.slow
@pytest.mark.skipif(
    not os.environ.get("MISSIONC_SLOW"),
    reason="a second heuristic run of the bent line (20 s; MISSIONC_SLOW=1)",
)
def test_the_plan_is_never_worse_than_the_heuristic_alone(
    plans: dict[ObjectiveKind, Plan],
) -> None:
    m = load_mission(LINE)
    geo = geometry(m)
    drones = fleet(m, reserves=False)
    routes = heuristic(m, geo, drones, float("inf"), single_sortie(m, geo, drones))
    assert routes is not None
    span = makespan(geo, routes) * m.timing.period
    assert plans[ObjectiveKind.MAKESPAN].objective <= span + 1e-9


def test_an_impossible_horizon_is_mc301_with_a_lower_bound_above_it() -> None:
    m = load_mission(SMALL)
    short = dataclasses.replace(m, timing=dataclasses.replace(m.timing, horizon=200.0))
    with pytest.raises(MissionError) as err:
        assign(short)
    (diag,) = err.value.diagnostics
    assert diag.code == "MC301"
    text = diag.message
    lower = float(text.split("no plan can finish before ")[1].split(" s")[0])
    need = float(text.split("the best plan found needs ")[1].split(" s")[0])
    assert 200.0 < lower <= need


def test_leg_minima_bound_holds_below_the_plan(plans: dict[ObjectiveKind, Plan]) -> None:
    m = load_mission(LINE)
    least = degree_bound(geometry(m), fleet(m, False), in_periods=False)
    assert 0.0 < least <= plans[ObjectiveKind.DISTANCE].objective


_ASSIGN = """
import dataclasses, json, sys
from missionc.assign import assign, plan_to_json
from missionc.check.mission_file import load_mission
from missionc.ir.mission import Objective, ObjectiveKind
m = load_mission(sys.argv[1])
m = dataclasses.replace(m, objective=Objective(kind=ObjectiveKind.DISTANCE))
print(json.dumps(plan_to_json(assign(m)), sort_keys=True))
"""


def _burn(stop: object) -> None:
    while not stop.is_set():  # type: ignore[attr-defined]
        sum(i * i for i in range(10_000))


def test_same_plan_on_a_busy_machine() -> None:
    """The stage stops on work, not time: a build beside CPU-burning processes gives the
    plan of a build on an idle machine, byte for byte."""

    def run() -> str:
        out = subprocess.run(
            [sys.executable, "-c", _ASSIGN, str(SMALL)],
            capture_output=True,
            text=True,
            check=True,
            timeout=600,
        )
        return out.stdout

    quiet = run()
    stop = multiprocessing.Event()
    burners = [multiprocessing.Process(target=_burn, args=(stop,)) for _ in range(2)]
    for p in burners:
        p.start()
    try:
        busy = run()
    finally:
        stop.set()
        for p in burners:
            p.join()
    assert busy == quiet
    assert json.loads(busy)["status"] != "time_limit"
