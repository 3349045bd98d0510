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

from missionc.assign.bounds import (
    degree_bound,
    lagrangian_bound,
    makespan_bound,
    single_sortie,
)
from missionc.assign.columns import Layout, with_ferries
from missionc.assign.incumbent import as_columns, finish, fleet, heuristic
from missionc.assign.master import MasterResult, solve_master
from missionc.assign.no_plan import no_plan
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
JOINT_FALLBACK_LIMIT = 100_000
"""Largest (trips × drones) for which the per-drone model also runs when neither the
heuristic nor the two stages found a plan."""

_STATUS = {
    "optimal": SolveStatus.OPTIMAL,
    "gap_limit": SolveStatus.GAP_LIMIT,
    "time_limit": SolveStatus.TIME_LIMIT,
    "work_limit": SolveStatus.WORK_LIMIT,
}


def layout(
    mission: Mission,
    geo: Geometry,
    pool: TripPool,
    *,
    reserves: bool,
    makespan: bool | None = None,
    seed: tuple[tuple[int, int], ...] = (),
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
        seed=seed,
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
    limited: bool = False
    """The wall-clock safety net stopped some search: not reproducible."""
    candidate_bound: float = 0.0
    """A lower bound over the plans made of the pool's trips only (not of the mission)."""

    @property
    def found(self) -> bool:
        """True when this outcome holds a plan (failures carry an infinite objective)."""
        return bool(np.isfinite(self.objective)) and self.status in _STATUS


def _ok(res: MasterResult) -> bool:
    return bool(np.isfinite(res.objective)) and res.status in _STATUS


def _floor(value: float) -> float:
    """A makespan is a whole number of periods: so is its bound (LP values carry noise)."""
    return float(np.ceil(value - 1e-6)) if np.isfinite(value) else value


def _joint(
    mission: Mission,
    geo: Geometry,
    pool: TripPool,
    reserves: bool,
    deadline: float,
    gap: float,
    seed: tuple[tuple[int, int], ...],
) -> Outcome:
    """Per-drone master over the whole pool; makespan lexicographically, then distance.
    Its bound holds for the mission: the Lagrangian bound of its LP over every trip, or the
    master's own when the pool holds every trip."""
    makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    lay = layout(mission, geo, pool, reserves=reserves, seed=seed)
    lay = dataclasses.replace(lay, warm_start=False)
    res = solve_master(lay, _left(deadline), gap)
    bound = _lp_bound(lay, res, geo, fleet(mission, reserves))
    pooled = _finite(res.bound) if res.certified else 0.0
    if pool.complete:
        bound = max(bound, pooled)
    if not _ok(res):
        status = "infeasible" if res.status == "infeasible" and pool.complete else res.status
        return Outcome((), np.inf, bound, status, "joint", res.n_columns, res.limited, pooled)
    if not makespan:
        return Outcome(
            res.chosen,
            res.objective,
            bound,
            res.status,
            "joint",
            res.n_columns,
            res.limited,
            pooled,
        )
    period = mission.timing.period
    chosen = res.chosen
    capped = dataclasses.replace(geo, horizon=round(res.objective))
    lay_d = layout(mission, capped, pool, reserves=reserves, makespan=False, seed=_pairs(chosen))
    res_d = solve_master(dataclasses.replace(lay_d, warm_start=False), _left(deadline), gap)
    if _ok(res_d):
        chosen = res_d.chosen
    limited = res.limited or res_d.limited
    return Outcome(
        chosen,
        _objective(mission, geo, pool, chosen),
        _floor(bound) * period,
        res.status,
        "joint",
        res.n_columns,
        limited,
        _floor(pooled) * period,
    )


def _lp_bound(lay: Layout, res: MasterResult, geo: Geometry, drones: tuple[int, ...]) -> float:
    """A bound over every plan: the Lagrangian bound of a master's LP over every trip, and
    for distance the leg-minima bound (`degree_bound`)."""
    value = None
    if res.duals.shape[0] == lay.n_rows:
        value = lagrangian_bound(lay, res.duals, res.lp_bound, geo, drones)
    best = 0.0 if value is None else max(0.0, value)
    if not lay.makespan and not lay.time_cost:
        best = max(best, degree_bound(geo, drones, in_periods=False))
    return best


def _pairs(chosen: tuple[tuple[int, ...], ...]) -> tuple[tuple[int, int], ...]:
    """(trip, drone) pairs of a plan."""
    return tuple((r, d) for d, per in enumerate(chosen) for r in per)


def _two_stage(
    mission: Mission,
    geo: Geometry,
    pool: TripPool,
    reserves: bool,
    deadline: float,
    gap: float,
    seed: tuple[tuple[int, int], ...],
) -> Outcome:
    """Select trips for the fleet, then give them to drones (see `twostage`). The heuristic's
    plan (`seed`) is a column of both stages. The distance bound is the selection LP's over
    every trip; the makespan bound is added by the caller."""
    makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    drones = fleet(mission, reserves)
    seeded = tuple(r for r, _ in seed if pool.size[r] > 0)
    sel_layout = selection_layout(mission, geo, pool, reserves=reserves)
    sel_layout = dataclasses.replace(sel_layout, seed=tuple((r, 0) for r in seeded))
    sel = solve_master(sel_layout, _left(deadline), gap)
    bound = 0.0 if makespan else _lp_bound(sel_layout, sel, geo, drones)
    pooled = _finite(sel.bound) if sel.certified and not makespan else 0.0
    limited = sel.limited
    if _ok(sel):
        trips = tuple(r for r in sel.chosen[0] if pool.size[r] > 0)
    elif sel.status == "infeasible" and pool.complete:
        return Outcome((), np.inf, bound, "infeasible", "two-stage", sel.n_columns, limited)
    else:
        cap = min((mission.drones[d].capacity for d in drones), default=0)
        greedy = seeded or greedy_selection(geo, pool, cap)
        if not greedy:
            return Outcome((), np.inf, bound, "no_solution", "two-stage", sel.n_columns, limited)
        trips = greedy
    sub, keep = subpool(pool, tuple(sorted(set(trips) | set(seeded))))
    where = {int(r): k for k, r in enumerate(keep.tolist())}
    sub_seed = tuple((where[r], d) for r, d in seed if r in where)
    lay = layout(mission, geo, sub, reserves=reserves, seed=sub_seed)
    res = solve_master(lay, _left(deadline), gap)
    limited |= res.limited
    n_cols = sel.n_columns + res.n_columns
    if not _ok(res):
        listed = list_schedule(mission, geo, pool, trips, reserves=reserves)
        if listed is None:
            return Outcome((), np.inf, bound, "no_solution", "two-stage", n_cols, limited)
        obj = _objective(mission, geo, pool, listed)
        return Outcome(listed, obj, bound, "gap_limit", "two-stage+list", n_cols, limited, pooled)
    per_sub = res.chosen
    if makespan:
        capped = dataclasses.replace(geo, horizon=round(res.objective))
        lay_d = layout(
            mission, capped, sub, reserves=reserves, makespan=False, seed=_pairs(res.chosen)
        )
        res_d = solve_master(lay_d, _left(deadline), gap)
        limited |= res_d.limited
        per_sub = res_d.chosen if _ok(res_d) else res.chosen
    chosen = tuple(tuple(sorted(int(keep[r]) for r in per)) for per in per_sub)
    obj = _objective(mission, geo, pool, chosen)
    return Outcome(chosen, obj, bound, res.status, "two-stage", n_cols, limited, pooled)


def _objective(
    mission: Mission, geo: Geometry, pool: TripPool, chosen: tuple[tuple[int, ...], ...]
) -> float:
    """A plan's objective: metres of distance, or seconds of makespan."""
    if mission.objective.kind is ObjectiveKind.MAKESPAN:
        return finish(geo, pool, chosen) * mission.timing.period
    return float(sum(pool.dist[r] for per in chosen for r in per))


def _better(a: Outcome, b: Outcome, gap: float) -> Outcome:
    """The better plan of two solves of the same problem, with the best of their bounds
    (every bound here holds for the mission, found plan or not)."""
    bound = max(_finite(a.bound), _finite(b.bound))
    best = b if b.found and (not a.found or b.objective < a.objective - 1e-9) else a
    limited = a.limited or b.limited
    status = best.status
    if best.found:
        bound = min(bound, best.objective)
        status = _status(best.objective, bound, gap, limited)
    elif "infeasible" in (a.status, b.status):
        status = "infeasible"
    pooled = max(a.candidate_bound, b.candidate_bound, bound)
    return Outcome(
        best.chosen,
        best.objective,
        bound,
        status,
        f"{a.method}+{b.method}",
        a.n_columns + b.n_columns,
        limited,
        min(pooled, best.objective) if best.found else pooled,
    )


def _finite(x: float) -> float:
    return x if np.isfinite(x) else 0.0


def _status(obj: float, bound: float, gap: float, limited: bool) -> str:
    """optimal within `gap` of a bound of every plan; else time_limit when the safety net
    stopped some search, work_limit when the deterministic work limits did."""
    if (obj - bound) <= max(gap * abs(obj), 1e-6):
        return "optimal"
    return "time_limit" if limited else "work_limit"


def _left(until: float) -> float:
    return max(1.0, until - time.monotonic())


def _heuristic(
    mission: Mission, geo: Geometry, pool: TripPool, reserves: bool, deadline: float
) -> tuple[TripPool, Outcome | None]:
    """The routing heuristic's plan as pool columns (the pool grows by its trips)."""
    drones = fleet(mission, reserves)
    routes = heuristic(mission, geo, drones, deadline, single_sortie(mission, geo, drones))
    if routes is None:
        return pool, None
    pool, chosen = as_columns(pool, geo, routes)
    obj = _objective(mission, geo, pool, chosen)
    return pool, Outcome(chosen, obj, 0.0, "gap_limit", "heuristic", 0, routes.limited)


def _plan_of_fleet(
    mission: Mission, geo: Geometry, pool: TripPool, reserves: bool, deadline: float, gap: float
) -> tuple[TripPool, Outcome]:
    """Heuristic, then the master seeded with its plan; the better plan, and the best
    bound of the mission for this fleet. A small pool holding every trip needs no
    heuristic: the master over it is exact."""
    exact = pool.complete and len(pool) * len(mission.drones) <= JOINT_LIMIT
    inc = None
    if not exact:  # over a small complete pool the master is exact: nothing to seed
        pool, inc = _heuristic(mission, geo, pool, reserves, deadline)
    seed = _pairs(inc.chosen) if inc is not None else ()
    if len(pool) * len(mission.drones) <= JOINT_LIMIT:
        out = _joint(mission, geo, pool, reserves, deadline, gap, seed)
    else:
        out = _two_stage(mission, geo, pool, reserves, deadline, gap, seed)
        joint_ok = len(pool) * len(mission.drones) <= JOINT_FALLBACK_LIMIT
        if not out.found and inc is None and joint_ok:
            out = _better(out, _joint(mission, geo, pool, reserves, deadline, gap, seed), gap)
    if inc is not None:
        out = _better(out, inc, gap)  # equal plans: the master's
    if mission.objective.kind is ObjectiveKind.MAKESPAN:
        span = makespan_bound(mission, geo, pool, reserves, deadline) * mission.timing.period
        out = dataclasses.replace(out, bound=max(out.bound, span))
        if out.found:
            bound = min(out.bound, out.objective)
            out = dataclasses.replace(
                out, bound=bound, status=_status(out.objective, bound, gap, out.limited)
            )
    return pool, out


def solve(
    mission: Mission, time_limit: float | None = None, gap: float | None = None
) -> tuple[Plan, Outcome]:
    """Run the stage; see the module docstring."""
    sink = DiagnosticSink()
    tl = mission.solver.assign_time_limit if time_limit is None else time_limit
    g = mission.solver.assign_gap if gap is None else gap
    deadline = time.monotonic() + tl
    geo = geometry(mission)
    if not mission.drones:
        sink.error("MC302", "the mission has no drone to install the diverters", mission.span)
        sink.check()
    _unreachable(mission, geo, sink)
    sink.check()
    pool = with_ferries(trip_pool(mission, geo), geo)
    has_reserve = any(d.role is DroneRole.RESERVE for d in mission.drones)
    out = Outcome((), np.inf, 0.0, "no_solution", "none", 0)
    for reserves in (False, True) if has_reserve else (False,):
        pool, out = _plan_of_fleet(mission, geo, pool, reserves, deadline, g)
        if out.found:
            break
    if not out.found:
        no_plan(mission, geo, pool, out.status == "infeasible", tl, out.limited)
    plans = drone_plans(mission, geo, pool, out.chosen)
    bound = float(min(out.bound, out.objective))
    status = _status(out.objective, bound, g, out.limited)
    plan = Plan(
        mission=mission.name,
        objective_kind=mission.objective.kind,
        objective=float(out.objective),
        bound=bound,
        gap=max(0.0, (out.objective - bound) / max(abs(out.objective), 1e-9)),
        status=_STATUS[status],
        drones=plans,
        total_distance=total_length(plans),
        makespan=max((p.finish for p in plans), default=0.0),
        candidate_bound=float(min(max(out.candidate_bound, bound), out.objective)),
    )
    return plan, out
