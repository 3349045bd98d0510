"""The assignment stage: Mission IR → Plan IR (paper eq. 4, as trip set partitioning).

Input: a checked Mission. Output: a Plan whose sorties cover every target once, chain from
each drone's start station to its home and fit the horizon; or MissionError with MC301 (no
plan fits the horizon), MC302 (a target no drone can reach and leave within the horizon) or
MC303 (the solver failed).

Objectives: `distance` minimises the total distance (centre to centre); `makespan` is
lexicographic: the smallest makespan first (Plan.objective, bound and gap are in seconds of
makespan), then the shortest total distance among the plans of that makespan.

Reserve drones first get no target: only when no plan of the active drones fits the horizon
is the problem solved again with the reserves allowed to work.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from missionc.assign.columns import Layout, with_ferries
from missionc.assign.master import MasterResult, solve_master
from missionc.assign.schedule import drone_plans, total_length
from missionc.assign.trips import Geometry, TripPool, geometry, trip_pool
from missionc.diagnostics import DiagnosticSink
from missionc.ir.mission import DroneRole, Mission, ObjectiveKind
from missionc.ir.plan import Plan, SolveStatus

_STATUS = {
    "optimal": SolveStatus.OPTIMAL,
    "gap_limit": SolveStatus.GAP_LIMIT,
    "time_limit": SolveStatus.TIME_LIMIT,
}


def layout(
    mission: Mission, geo: Geometry, pool: TripPool, *, reserves: bool, makespan: bool | None = None
) -> Layout:
    """The master layout; trips with targets are usable by active drones (and reserves when
    `reserves`) within their capacity; ferries by every drone; home ends only by their owner."""
    n_drones = len(mission.drones)
    usable = np.zeros((n_drones, len(pool)), dtype=bool)
    n_st = geo.n_stations
    for d, drone in enumerate(mission.drones):
        works = drone.role is DroneRole.ACTIVE or reserves
        ok = (pool.size <= drone.capacity) & ((pool.size == 0) | works)
        ok &= (pool.end < n_st) | (pool.end == geo.home[d])
        usable[d] = ok
    if makespan is None:
        makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    active = tuple(d for d, dr in enumerate(mission.drones) if dr.role is DroneRole.ACTIVE)
    return Layout(
        pool=pool,
        geo=geo,
        n_targets=len(mission.targets),
        n_drones=n_drones,
        n_nodes=len(geo.node_names),
        makespan=makespan,
        period=mission.timing.period,
        balance=mission.objective.balance,
        active=active,
        usable=usable,
    )


def _unreachable(mission: Mission, geo: Geometry, sink: DiagnosticSink) -> None:
    """MC302 for each target no drone can serve in one sortie start → target → home."""
    for j, tgt in enumerate(mission.targets):
        best = None
        for d in range(len(mission.drones)):
            s, h = int(geo.start[d]), int(geo.home[d])
            t = int(geo.t_st[d][s, j]) + geo.install + int(geo.t_tn[d][j, h])
            best = t if best is None else min(best, t)
        if best is None or best > geo.horizon:
            need = "no drone" if best is None else f"{best * mission.timing.period:g} s"
            sink.error(
                "MC302",
                f"target `{tgt.name}` cannot be reached and left within the horizon "
                f"({mission.timing.horizon:g} s): the quickest single sortie takes {need}",
                tgt.span,
                hint="move a station closer, raise the drones' limits or the horizon",
            )


def _over_horizon(
    mission: Mission,
    geo: Geometry,
    pool: TripPool,
    time_limit: float,
    gap: float,
    sink: DiagnosticSink,
    *,
    proven: bool,
) -> None:
    """MC301: solve again without the horizon to say by how much and who is the bottleneck."""
    period = mission.timing.period
    relaxed = dataclasses.replace(geo, horizon=geo.horizon * 50 + 10_000)
    res = solve_master(
        layout(mission, relaxed, pool, reserves=True, makespan=True), time_limit, max(gap, 1e-3)
    )
    notes: list[str] = []
    if not proven:
        notes.append("not proven impossible: the solver found no plan within its limits")
    msg = f"no assignment fits the horizon of {mission.timing.horizon:g} s"
    span = mission.span
    if res.chosen:
        plans = drone_plans(mission, relaxed, pool, res.chosen)
        worst = max(plans, key=lambda p: (p.finish, p.drone))
        over = worst.finish - mission.timing.horizon
        msg += (
            f": the quickest plan found needs {worst.finish:g} s ({over:g} s too long), "
            f"drone `{worst.drone}` finishes last"
        )
        if np.isfinite(res.bound):
            notes.append(f"no plan can finish before {res.bound * period:g} s")
        span = mission.drone(worst.drone).span
        j_worst = max(
            range(len(mission.targets)),
            key=lambda j: (
                min(
                    int(geo.t_st[d][s, j]) + int(geo.t_tn[d][j, s])
                    for d in range(len(mission.drones))
                    for s in range(geo.n_stations)
                ),
                mission.targets[j].name,
            ),
            default=None,
        )
        if j_worst is not None:
            t = mission.targets[j_worst]
            notes.append(f"the farthest target from any station is `{t.name}`")
    sink.error(
        "MC301",
        msg,
        span,
        hint="raise timing.horizon, add drones or stations, or raise the capacity",
        notes=tuple(notes),
    )


def solve(
    mission: Mission, time_limit: float | None = None, gap: float | None = None
) -> tuple[Plan, MasterResult, Layout]:
    """Run the stage; see the module docstring."""
    sink = DiagnosticSink()
    tl = mission.solver.assign_time_limit if time_limit is None else time_limit
    g = mission.solver.assign_gap if gap is None else gap
    geo = geometry(mission)
    if not mission.drones:
        sink.error("MC302", "the mission has no drone to install the diverters", mission.span)
        sink.check()
    _unreachable(mission, geo, sink)
    sink.check()
    pool = with_ferries(trip_pool(mission, geo), geo)
    makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    reserves = False
    lay = layout(mission, geo, pool, reserves=False)
    res = solve_master(lay, tl, g)
    has_reserve = any(d.role is DroneRole.RESERVE for d in mission.drones)
    if res.status in ("infeasible", "no_solution") and has_reserve:
        reserves = True
        lay = layout(mission, geo, pool, reserves=True)
        res = solve_master(lay, tl, g)
    first = res
    if makespan and res.chosen and res.status in _STATUS:
        # second objective: the shortest plan within the makespan found
        capped = dataclasses.replace(geo, horizon=round(res.objective))
        lay_d = layout(mission, capped, pool, reserves=reserves, makespan=False)
        res_d = solve_master(lay_d, tl, g)
        if res_d.chosen and res_d.status in _STATUS:
            res, lay = res_d, lay_d
    if res.status in ("infeasible", "no_solution"):
        _over_horizon(mission, geo, pool, tl, g, sink, proven=res.status == "infeasible")
        sink.check()
    if res.status not in _STATUS or not res.chosen:
        sink.error(
            "MC303",
            f"the assignment solver failed (status {res.status}) within {tl:g} s",
            mission.span,
            hint="raise solver.assignment.time_limit or loosen solver.assignment.gap",
        )
        sink.check()
    plans = drone_plans(mission, geo, pool, res.chosen)
    if makespan:
        period = mission.timing.period
        obj, bound, status = first.objective * period, first.bound * period, first.status
    else:
        obj, bound, status = float(res.objective), float(res.bound), res.status
    gap_value = max(0.0, (obj - bound) / max(abs(obj), 1e-9))
    plan = Plan(
        mission=mission.name,
        objective_kind=mission.objective.kind,
        objective=obj,
        bound=bound,
        gap=gap_value,
        status=_STATUS[status],
        drones=plans,
        total_distance=total_length(plans),
        makespan=max((p.finish for p in plans), default=0.0),
    )
    return plan, res, lay
