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

A drone with `available_from` > 0 takes off first at that time rounded up to the period
(`Geometry.ready`): it works within the rest of the horizon and the makespan counts its
waiting time.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from missionc.assign.columns import Layout, with_ferries
from missionc.assign.master import MasterResult, column_generation, solve_master
from missionc.assign.schedule import drone_plans, total_length
from missionc.assign.trips import Geometry, TripPool, geometry, trip_pool
from missionc.assign.twostage import (
    greedy_selection,
    list_schedule,
    selection_layout,
    subpool,
)
from missionc.diagnostics import DiagnosticSink
from missionc.ir.mission import DroneRole, Mission, ObjectiveKind
from missionc.ir.plan import Plan, SolveStatus

JOINT_LIMIT = 20_000
"""Largest (trips × drones) solved by the per-drone model directly; above, two stages."""
JOINT_FALLBACK_LIMIT = 400_000
"""Largest (trips × drones) for which the per-drone model also runs, in the time left,
when the two stages did not prove optimality."""

_STATUS = {
    "optimal": SolveStatus.OPTIMAL,
    "gap_limit": SolveStatus.GAP_LIMIT,
    "time_limit": SolveStatus.TIME_LIMIT,
}


def layout(
    mission: Mission, geo: Geometry, pool: TripPool, *, reserves: bool, makespan: bool | None = None
) -> Layout:
    """The master layout; trips with targets are usable by active drones (and reserves when
    `reserves`) within their capacity; ferries by every drone; home ends only by their owner;
    a drone ready at r_d uses no trip longer than H − r_d."""
    n_drones = len(mission.drones)
    usable = np.zeros((n_drones, len(pool)), dtype=bool)
    n_st = geo.n_stations
    late = bool(np.any(geo.ready > 0))
    for d, drone in enumerate(mission.drones):
        works = drone.role is DroneRole.ACTIVE or reserves
        ok = (pool.size <= drone.capacity) & ((pool.size == 0) | works)
        ok &= (pool.end < n_st) | (pool.end == geo.home[d])
        if late:
            ok &= pool.time[d] <= geo.horizon - int(geo.ready[d])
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
        ready=tuple(int(r) for r in geo.ready) if late else (),
    )


def _unreachable(mission: Mission, geo: Geometry, sink: DiagnosticSink) -> None:
    """MC302 for each target no drone can serve in one sortie start → target → home, from
    its ready time."""
    period = mission.timing.period
    for j, tgt in enumerate(mission.targets):
        best: tuple[int, int] | None = None
        for d in range(len(mission.drones)):
            s, h = int(geo.start[d]), int(geo.home[d])
            t = int(geo.t_st[d][s, j]) + geo.install + int(geo.t_tn[d][j, h])
            r = int(geo.ready[d])
            if best is None or r + t < sum(best):
                best = (r, t)
        if best is None or sum(best) > geo.horizon:
            need = "no drone" if best is None else f"{best[1] * period:g} s"
            if best is not None and best[0]:
                need += f" after its drone is available at {best[0] * period:g} s"
            sink.error(
                "MC302",
                f"target `{tgt.name}` cannot be reached and left within the horizon "
                f"({mission.timing.horizon:g} s): the quickest single sortie takes {need}",
                tgt.span,
                hint="move a station closer, raise the drones' limits or the horizon"
                + (", or make the drones available earlier" if best and best[0] else ""),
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
) -> Outcome:
    """MC301: solve again without the horizon to say by how much and who is the bottleneck.
    When that plan fits the horizon after all (the first solve only ran out of time), it is
    returned as the outcome (status time_limit) and nothing is reported."""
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
    if _ok(res):
        plans = drone_plans(mission, relaxed, pool, res.chosen)
        worst = max(plans, key=lambda p: (p.finish, p.drone))
        over = worst.finish - mission.timing.horizon
        if over <= 0:
            dist = float(sum(pool.dist[r] for per in res.chosen for r in per))
            makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
            obj = worst.finish if makespan else dist
            return Outcome(res.chosen, obj, 0.0, "time_limit", "relaxed", res.n_columns)
        msg += (
            f": the quickest plan found needs {worst.finish:g} s ({over:g} s too long), "
            f"drone `{worst.drone}` finishes last"
        )
        if np.isfinite(res.bound):
            notes.append(f"no plan can finish before {res.bound * period:g} s")
        span = mission.drone(worst.drone).span
        wait = int(geo.ready[mission.drones.index(mission.drone(worst.drone))]) * period
        if wait:
            notes.append(f"drone `{worst.drone}` takes off no earlier than {wait:g} s")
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
    return Outcome((), np.inf, np.inf, "infeasible", "relaxed", res.n_columns)


@dataclass(frozen=True, slots=True)
class Outcome:
    """What the stage decided: trips per drone (pool indices), objective and bound in the
    objective's unit (metres, or seconds of makespan), solver status, and how."""

    chosen: tuple[tuple[int, ...], ...]
    objective: float
    bound: float
    status: str
    method: str
    n_columns: int

    @property
    def found(self) -> bool:
        """True when this outcome holds a plan (failures carry an infinite objective)."""
        return bool(np.isfinite(self.objective)) and self.status in _STATUS


def _ok(res: MasterResult) -> bool:
    return bool(np.isfinite(res.objective)) and res.status in _STATUS


def _joint(
    mission: Mission, geo: Geometry, pool: TripPool, reserves: bool, until: float, gap: float
) -> Outcome:
    """Per-drone master over the whole pool; makespan lexicographically, then distance."""
    makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    res = solve_master(layout(mission, geo, pool, reserves=reserves), _left(until), gap)
    if not _ok(res):
        return Outcome((), np.inf, res.bound, res.status, "joint", res.n_columns)
    if not makespan:
        return Outcome(res.chosen, res.objective, res.bound, res.status, "joint", res.n_columns)
    period = mission.timing.period
    chosen = res.chosen
    capped = dataclasses.replace(geo, horizon=round(res.objective))
    res_d = solve_master(
        layout(mission, capped, pool, reserves=reserves, makespan=False), _left(until), gap
    )
    if _ok(res_d):
        chosen = res_d.chosen
    # a makespan is a whole number of periods: so is its bound (LP values carry float noise)
    bound = float(np.ceil(res.bound - 1e-6)) if np.isfinite(res.bound) else res.bound
    return Outcome(
        chosen, res.objective * period, bound * period, res.status, "joint", res.n_columns
    )


def _makespan_bound(
    mission: Mission, geo: Geometry, pool: TripPool, reserves: bool, until: float
) -> float:
    """A lower bound on the makespan (periods), the largest of: the longest single-target
    sortie; the fleet's least total work (LP over the aggregated selection with trip time
    plus refill as cost) shared by its drones; the converged LP of the per-drone model
    (when the pool is small enough)."""
    single = 0
    for j in range(len(mission.targets)):
        single = max(
            single,
            min(
                int(geo.ready[d]) + int(geo.t_st[d][s, j]) + geo.install + int(geo.t_tn[d][j, e])
                for d in range(len(mission.drones))
                for s in range(geo.n_stations)
                for e in range(len(geo.node_names))
            ),
        )
    best = float(single)
    agg = selection_layout(mission, geo, pool, reserves=reserves)
    agg = dataclasses.replace(agg, time_cost=True, cuts=[], cache={})
    _, work, _, converged, _ = column_generation(agg, until=until)
    ready = sorted(
        int(geo.ready[d])
        for d, dr in enumerate(mission.drones)
        if dr.role is DroneRole.ACTIVE or reserves
    )
    fleet = len(ready)
    if converged and np.isfinite(work) and fleet:
        best = max(best, _share_bound(work, geo.refill, ready))
    if len(pool) * len(mission.drones) <= JOINT_FALLBACK_LIMIT and time.monotonic() < until:
        lay = layout(mission, geo, pool, reserves=reserves, makespan=True)
        _, value, _, converged, _ = column_generation(lay, until=until)
        if converged:
            best = max(best, float(np.ceil(value - 1e-6)))
    return best


def _share_bound(work: float, refill: int, ready: list[int]) -> float:
    """The least makespan M at which drones ready at `ready` (sorted) can do `work` (Σ of
    trip time + refill): Σ over the drones ready by M of (M − r + refill) ≥ work, the least M
    over the first k drones being max(r_k, ⌈(work + Σ r − k·refill) / k⌉)."""
    if not any(ready):
        fleet = len(ready)
        return float(np.ceil((work - refill * fleet) / fleet - 1e-6))
    best = np.inf
    for k in range(1, len(ready) + 1):
        m = np.ceil((work + sum(ready[:k]) - refill * k) / k - 1e-6)
        best = min(best, max(float(ready[k - 1]), float(m)))
    return float(best)


def _two_stage(
    mission: Mission, geo: Geometry, pool: TripPool, reserves: bool, until: float, gap: float
) -> Outcome:
    """Select trips for the fleet, then give them to drones (see `twostage`)."""
    makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    sel_layout = selection_layout(mission, geo, pool, reserves=reserves)
    sel = solve_master(sel_layout, (0.35 if makespan else 0.8) * _left(until), gap)
    if _ok(sel):
        trips = tuple(r for r in sel.chosen[0] if pool.size[r] > 0)
    elif sel.status == "infeasible":
        return Outcome((), np.inf, sel.bound, sel.status, "two-stage", sel.n_columns)
    else:
        fleet = [d for d in mission.drones if d.role is DroneRole.ACTIVE or reserves]
        cap = min((d.capacity for d in fleet), default=0)
        greedy = greedy_selection(geo, pool, cap)
        if greedy is None:
            return Outcome((), np.inf, sel.bound, sel.status, "two-stage", sel.n_columns)
        trips = greedy
        sel = dataclasses.replace(sel, status="time_limit")
    sub, keep = subpool(pool, trips)
    lb_span = 0.0
    if makespan:
        soon = time.monotonic() + 0.2 * max(0.0, until - time.monotonic())
        lb_span = _makespan_bound(mission, geo, pool, reserves, soon)
    share = 0.8 if makespan else 1.0
    res = solve_master(layout(mission, geo, sub, reserves=reserves), share * _left(until), gap)
    if not _ok(res):
        listed = list_schedule(mission, geo, pool, trips, reserves=reserves)
        if listed is None:
            fleet = [d for d in mission.drones if d.role is DroneRole.ACTIVE or reserves]
            rounds = greedy_selection(geo, pool, min((d.capacity for d in fleet), default=0))
            if rounds is not None:
                listed = list_schedule(mission, geo, pool, rounds, reserves=reserves)
        if listed is None:
            return Outcome((), np.inf, sel.bound, "no_solution", "two-stage", sel.n_columns)
        dist = float(sum(pool.dist[r] for per in listed for r in per))
        if not makespan:
            bound = min(sel.bound, dist) if sel.certified else 0.0
            return Outcome(listed, dist, bound, "time_limit", "two-stage+list", sel.n_columns)
        span = max(
            (
                int(geo.ready[d]) + sum(int(pool.time[d, r]) + geo.refill for r in per) - geo.refill
                if per
                else 0
            )
            for d, per in enumerate(listed)
        )
        period = mission.timing.period
        lb = min(lb_span, float(span))
        return Outcome(
            listed, span * period, lb * period, "time_limit", "two-stage+list", sel.n_columns
        )
    n_cols = sel.n_columns + res.n_columns
    if not makespan:
        chosen = tuple(tuple(int(keep[r]) for r in per) for per in res.chosen)
        bound = min(sel.bound, res.objective) if sel.certified else 0.0
        obj = res.objective
        status = _status(obj, bound, gap, sel.status, res.status)
        return Outcome(chosen, obj, bound, status, "two-stage", n_cols)
    period = mission.timing.period
    capped = dataclasses.replace(geo, horizon=round(res.objective))
    res_d = solve_master(
        layout(mission, capped, sub, reserves=reserves, makespan=False), _left(until), gap
    )
    per_sub = res_d.chosen if _ok(res_d) else res.chosen
    chosen = tuple(tuple(int(keep[r]) for r in per) for per in per_sub)
    lb = lb_span
    obj, bound = res.objective * period, min(lb, res.objective) * period
    status = _status(obj, bound, gap, "optimal", res.status)
    return Outcome(chosen, obj, bound, status, "two-stage", n_cols)


def _better(a: Outcome, b: Outcome, gap: float) -> Outcome:
    """The better plan of two solves of the same problem, with the best of their bounds."""
    bound = max(
        a.bound if a.found or a.status == "infeasible" else 0.0, b.bound if b.found else 0.0
    )
    best = b if b.found and (not a.found or b.objective < a.objective - 1e-9) else a
    if not best.found:
        return best
    bound = min(bound, best.objective)
    status = _status(best.objective, bound, gap, a.status, b.status)
    return Outcome(
        best.chosen,
        best.objective,
        bound,
        status,
        f"{a.method}+{b.method}",
        a.n_columns + b.n_columns,
    )


def _status(obj: float, bound: float, gap: float, *statuses: str) -> str:
    if (obj - bound) <= max(gap * abs(obj), 1e-6):
        return "optimal"
    if "time_limit" in statuses:
        return "time_limit"
    return "gap_limit"


def _left(until: float) -> float:
    return max(1.0, until - time.monotonic())


def solve(
    mission: Mission, time_limit: float | None = None, gap: float | None = None
) -> tuple[Plan, Outcome]:
    """Run the stage; see the module docstring."""
    sink = DiagnosticSink()
    tl = mission.solver.assign_time_limit if time_limit is None else time_limit
    g = mission.solver.assign_gap if gap is None else gap
    until = time.monotonic() + tl
    geo = geometry(mission)
    if not mission.drones:
        sink.error("MC302", "the mission has no drone to install the diverters", mission.span)
        sink.check()
    _unreachable(mission, geo, sink)
    sink.check()
    pool = with_ferries(trip_pool(mission, geo), geo)
    small = len(pool) * len(mission.drones) <= JOINT_LIMIT
    has_reserve = any(d.role is DroneRole.RESERVE for d in mission.drones)
    out = Outcome((), np.inf, np.inf, "no_solution", "none", 0)
    for reserves in (False, True) if has_reserve else (False,):
        if small:
            out = _joint(mission, geo, pool, reserves, until, g)
        else:
            out = _two_stage(mission, geo, pool, reserves, until, g)
            joint_ok = len(pool) * len(mission.drones) <= JOINT_FALLBACK_LIMIT
            if out.status != "optimal" and out.status != "infeasible" and joint_ok:
                out = _better(out, _joint(mission, geo, pool, reserves, until, g), g)
        if out.found:
            break
    if not out.found and (out.status == "infeasible" or (small and out.status == "no_solution")):
        out = _over_horizon(mission, geo, pool, tl, g, sink, proven=out.status == "infeasible")
        sink.check()
    if not out.found or out.status not in _STATUS:
        sink.error(
            "MC303",
            f"the assignment solver failed (status {out.status}) within {tl:g} s",
            mission.span,
            hint="raise solver.assignment.time_limit or loosen solver.assignment.gap",
        )
        sink.check()
    plans = drone_plans(mission, geo, pool, out.chosen)
    gap_value = max(0.0, (out.objective - out.bound) / max(abs(out.objective), 1e-9))
    plan = Plan(
        mission=mission.name,
        objective_kind=mission.objective.kind,
        objective=float(out.objective),
        bound=float(min(out.bound, out.objective)),
        gap=gap_value,
        status=_STATUS[out.status],
        drones=plans,
        total_distance=total_length(plans),
        makespan=max((p.finish for p in plans), default=0.0),
    )
    return plan, out
