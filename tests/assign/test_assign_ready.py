"""Drones with a ready time (`available_from`): the assignment optimum equals an exhaustive
search that starts each drone at its ready time, no drone takes off earlier, the horizon
holds, the two-stage path and the bounds count the ready times, and the messages say so."""

from __future__ import annotations

import dataclasses
import importlib
import math

import numpy as np
import pytest
from assign_builders import drone, mission, station
from assign_check import check_plan
from test_assign_exhaustive import best_split, drone_options

from missionc.assign import assign
from missionc.assign.bounds import share_bound
from missionc.assign.columns import with_ferries
from missionc.assign.schedule import drone_plans
from missionc.assign.trips import geometry, trip_pool
from missionc.assign.twostage import greedy_selection, list_schedule
from missionc.diagnostics import MissionError
from missionc.ir.mission import Mission, ObjectiveKind
from missionc.ir.plan import Plan, SolveStatus


def _ready(m: Mission, *times: float) -> Mission:
    drones = tuple(
        dataclasses.replace(d, available_from=t) for d, t in zip(m.drones, times, strict=True)
    )
    return dataclasses.replace(m, drones=drones)


def exhaustive_ready(m: Mission) -> tuple[float, tuple[float, float]]:
    """(least distance, (least makespan in periods, least distance at it)) over every split
    of the targets between the two drones, each drone's schedule starting at its ready time
    (rounded up to the period) and finishing within the horizon."""
    geo = geometry(m)
    n = len(m.targets)
    ready = [math.ceil(d.available_from / m.timing.period - 1e-9) for d in m.drones]
    per = []
    for d, dr in enumerate(m.drones):
        g = dataclasses.replace(geo, horizon=geo.horizon - ready[d])
        opts = drone_options(g, d, dr.capacity)
        # an idle drone (no sortie) finishes at 0; a flying one at its ready time + work
        per.append(
            {
                k: tuple((0 if t == 0 and not k else ready[d] + t, dist) for t, dist in v)
                for k, v in opts.items()
            }
        )
    return best_split(per, n)


def _instance(seed: int, kind: ObjectiveKind, horizon: float) -> Mission:
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(5, 7))
    xs = np.sort(rng.uniform(0, 30, n))
    targets = [(float(x), float(rng.uniform(-1, 1)), float(rng.uniform(8, 11))) for x in xs]
    rs1, rs2 = station("rs1", 6, -7), station("rs2", 24, -7)
    caps = [(2, 3), (3, 2), (2, 2)][seed % 3]
    drones = [drone("d1", rs1, caps[0]), drone("d2", rs2 if seed % 2 else rs1, caps[1])]
    return mission(targets, [rs1, rs2], drones, kind=kind, horizon=horizon)


def _check_ready(m: Mission, plan: Plan) -> None:
    """Each drone's first take-off is at or after its ready time (rounded up to the period)."""
    check_plan(m, plan)
    for dp in plan.drones:
        if dp.sorties:
            r = math.ceil(m.drone(dp.drone).available_from / m.timing.period - 1e-9)
            assert dp.sorties[0].takeoff >= r * m.timing.period - 1e-9


# (seed, horizon, ready times): late second drone, late first drone, both late, a ready time
# off the period grid, and tight horizons where the ready time decides who does what
CASES = [
    (0, 10_000.0, (0.0, 40.0)),
    (1, 10_000.0, (35.0, 0.0)),
    (2, 10_000.0, (20.0, 60.5)),
    (3, 200.0, (0.0, 90.0)),
    (1, 170.0, (70.0, 10.0)),
    (2, 260.0, (150.0, 0.0)),
]


@pytest.mark.parametrize(("seed", "horizon", "ready"), CASES)
def test_ready_optimum_equals_exhaustive(
    seed: int, horizon: float, ready: tuple[float, float]
) -> None:
    m_dist = _ready(_instance(seed, ObjectiveKind.DISTANCE, horizon), *ready)
    m_mk = _ready(_instance(seed, ObjectiveKind.MAKESPAN, horizon), *ready)
    best_dist, (best_mk, dist_at_mk) = exhaustive_ready(m_dist)
    if not np.isfinite(best_dist):
        pytest.skip("instance has no plan within the horizon")
    plan = assign(m_dist)
    _check_ready(m_dist, plan)
    assert plan.status is SolveStatus.OPTIMAL
    assert plan.objective == pytest.approx(best_dist, abs=1e-6)
    plan = assign(m_mk)
    _check_ready(m_mk, plan)
    assert plan.status is SolveStatus.OPTIMAL
    assert plan.makespan == pytest.approx(best_mk * m_mk.timing.period)
    assert plan.objective == pytest.approx(plan.makespan)
    assert plan.bound <= plan.objective + 1e-6
    assert plan.total_distance == pytest.approx(dist_at_mk, abs=1e-6)


def test_ready_time_changes_the_plan() -> None:
    """The makespan optimum with a late drone differs from (and is not better than) the one
    with every drone ready at 0, and the late drone waits."""
    m0 = _instance(0, ObjectiveKind.MAKESPAN, 10_000.0)
    m = _ready(m0, 0.0, 40.0)
    p0, p = assign(m0), assign(m)
    assert p.makespan >= p0.makespan - 1e-9
    late = p.drone_plan("d2").sorties
    assert not late or late[0].takeoff >= 40.0
    early = p0.drone_plan("d2").sorties
    assert early and early[0].takeoff == 0.0


def test_drone_ready_near_the_horizon_takes_no_work() -> None:
    """A drone ready too late for any sortie stays idle; the other does everything."""
    m = _ready(_instance(0, ObjectiveKind.MAKESPAN, 400.0), 0.0, 390.0)
    plan = assign(m)
    _check_ready(m, plan)
    assert not plan.drone_plan("d2").sorties


def test_over_horizon_names_the_late_drone() -> None:
    """MC301 when the ready time leaves too little of the horizon, with a note saying when the
    drone finishing last can take off."""
    rs1 = station("rs1", 6, -7)
    targets = [(float(x), 0.0, 10.0) for x in (0, 5, 10, 15)]
    m = mission(targets, [rs1], [drone("d1", rs1, 2)], kind=ObjectiveKind.MAKESPAN, horizon=130)
    assign(m)  # fits from 0
    with pytest.raises(MissionError) as exc:
        assign(_ready(m, 40.0))
    (d,) = exc.value.diagnostics
    assert d.code == "MC301"
    assert any("takes off no earlier than 40 s" in n for n in d.notes)


def test_unreachable_counts_the_ready_time() -> None:
    """MC302 for a target that a drone could reach from 0 but not from its ready time."""
    rs1 = station("rs1", 0, -7)
    m = mission([(20.0, 0.0, 10.0)], [rs1], [drone("d1", rs1, 1)], horizon=60.0)
    assign(m)
    with pytest.raises(MissionError) as exc:
        assign(_ready(m, 45.0))
    (d,) = exc.value.diagnostics
    assert d.code == "MC302"
    assert "after its drone is available at 45 s" in d.message


@pytest.mark.parametrize("ready", [(0.0, 40.0), (30.0, 0.0), (25.0, 55.0)])
def test_list_schedule_starts_at_the_ready_time(ready: tuple[float, float]) -> None:
    """The solver-free fallback of the two-stage path: its plan chains, respects the ready
    times and the horizon (checked on the timed plan)."""
    m = _ready(_instance(2, ObjectiveKind.MAKESPAN, 10_000.0), *ready)
    geo = geometry(m)
    pool = with_ferries(trip_pool(m, geo), geo)
    trips = greedy_selection(geo, pool, 2)
    assert trips is not None
    listed = list_schedule(m, geo, pool, trips, reserves=False)
    assert listed is not None
    plans = drone_plans(m, geo, pool, listed)
    for dp in plans:
        if dp.sorties:
            assert dp.sorties[0].takeoff >= ready[m.drones.index(m.drone(dp.drone))]
    # the same trips with a horizon just below the list schedule's finish: rejected
    finish = max(dp.finish for dp in plans)
    short = dataclasses.replace(geo, horizon=round(finish / m.timing.period) - 1)
    assert list_schedule(m, short, pool, trips, reserves=False) is None


def test_two_stage_path_with_ready_times(monkeypatch: pytest.MonkeyPatch) -> None:
    """Forced through the two-stage path, the answer is still the exhaustive optimum."""
    monkeypatch.setattr(importlib.import_module("missionc.assign.solve"), "JOINT_LIMIT", 0)
    m = _ready(_instance(3, ObjectiveKind.MAKESPAN, 200.0), 0.0, 90.0)
    _, (best_mk, _) = exhaustive_ready(m)
    plan = assign(m)
    _check_ready(m, plan)
    assert plan.makespan == pytest.approx(best_mk * m.timing.period)
    m = _ready(_instance(0, ObjectiveKind.DISTANCE, 10_000.0), 0.0, 40.0)
    best_dist, _ = exhaustive_ready(m)
    plan = assign(m)
    _check_ready(m, plan)
    assert plan.objective == pytest.approx(best_dist, abs=1e-6)


def _share_brute(work: float, refill: int, ready: list[int]) -> float:
    m = 0
    while sum(m - r + refill for r in ready if r <= m) < work - 1e-6:
        m += 1
    return float(m)


@pytest.mark.parametrize(
    ("work", "refill", "ready"),
    [(100.0, 5, [0, 0]), (100.0, 5, [0, 40]), (37.5, 3, [10, 10, 80]), (12.0, 0, [0, 30])],
)
def test_share_bound_equals_brute_force(work: float, refill: int, ready: list[int]) -> None:
    assert share_bound(work, refill, sorted(ready)) == _share_brute(work, refill, sorted(ready))
