"""The routing heuristic's plan: PyVRP on the stage's own leg lengths and leg times.

Input: the Mission, its `Geometry`, the drones allowed to work, a shift limit (periods) and a
deterministic work budget. Output: `Routes`, per drone its sorties (start station, targets in
flying order, end node), or None when PyVRP found no plan within the limits.

The routing problem: one vehicle per drone (its capacity, its start station and home, every
station as a reload depot, its own duration profile from `Geometry.t_*`), each diverter a
client served for T_ins, T_rs spent at the start of every trip (PyVRP's depot service), and
a shift of `limit − ready + T_rs` periods (the first trip's T_rs is not flown: a drone
refills only between sorties). Distances are centimetres between centres, durations whole
periods, so a PyVRP route is a chain of pool trips with the same times as the master's.
Target-to-target legs not tested against the obstacles (`Geometry.checked`) are forbidden.

Makespan is not a PyVRP objective: `makespan_routes` bisects the shift limit, each probe
minimising distance within it, and keeps the plan of least makespan found. Every search
stops on a seeded iteration count (`Budget`), so the plan is the same on every machine; the
wall-clock limit is a safety net, and a search it stopped is marked `limited`.
"""

from __future__ import annotations

import itertools
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pyvrp import Client, Depot, Location, ProblemData, Solution, VehicleType, solve
from pyvrp.stop import MaxRuntime, StoppingCriterion

from missionc.assign.trips import Geometry, TripPool, trip_times
from missionc.ir.mission import DroneRole, Mission, ObjectiveKind

IntArray = NDArray[np.int64]

FORBIDDEN = 1 << 40
"""Length (cm) and duration (periods) of a leg the heuristic must not fly."""
SEED = 0
FEASIBLE_BELOW = 1 << 62
"""PyVRP reports the cost of an infeasible best solution as the largest integer."""


@dataclass(frozen=True, slots=True)
class Trip:
    """One sortie: start station, targets in flying order, end node (`Geometry` indices)."""

    start: int
    targets: tuple[int, ...]
    end: int


@dataclass(frozen=True, slots=True)
class Routes:
    """Sorties per mission drone; `limited` when a wall-clock safety net stopped a search."""

    trips: tuple[tuple[Trip, ...], ...]
    limited: bool


@dataclass(frozen=True, slots=True)
class Budget:
    """Work of one PyVRP search: at most `iterations`, or `stall` without improvement once
    it has a plan; `deadline` (time.monotonic) is the safety net."""

    iterations: int
    stall: int
    deadline: float

    @staticmethod
    def for_size(n_targets: int, deadline: float) -> Budget:
        """The default work for a mission of `n_targets`: 200 iterations a target up to 750
        targets' worth of 200 (each iteration costs more on a larger mission), 500 to 8,000."""
        its = int(np.clip(min(150_000 // max(n_targets, 1), 200 * n_targets), 500, 8_000))
        return Budget(its, max(500, its // 3), deadline)


class _Stop:
    """PyVRP stopping criterion: iterations, stall, or the safety net (recorded)."""

    def __init__(self, budget: Budget, first_feasible: bool = False) -> None:
        self.budget = budget
        self.first_feasible = first_feasible
        self.count = 0
        self.since = 0
        self.best = math.inf
        self.timed_out = False

    def __call__(self, best_cost: int) -> bool:
        self.count += 1
        if best_cost < self.best:
            self.best, self.since = best_cost, 0
        elif best_cost < FEASIBLE_BELOW:  # a search without a plan yet stalls on nothing
            self.since += 1
        if self.count > self.budget.iterations or self.since > self.budget.stall:
            return True
        if self.first_feasible and best_cost < FEASIBLE_BELOW:
            return True
        if time.monotonic() >= self.budget.deadline:
            self.timed_out = True
            return True
        return False


def fleet(mission: Mission, reserves: bool) -> tuple[int, ...]:
    """Indices of the drones that may install diverters."""
    return tuple(
        d for d, dr in enumerate(mission.drones) if dr.role is DroneRole.ACTIVE or reserves
    )


def _cm(x: NDArray[np.float64]) -> IntArray:
    return np.asarray(np.rint(100.0 * x), dtype=np.int64)


def _matrices(geo: Geometry, d: int) -> tuple[IntArray, IntArray]:
    """Distance (cm) and duration (periods) between nodes then targets, for drone d."""
    k, n, s = len(geo.node_names), len(geo.target_names), geo.n_stations
    size = k + n
    dist = np.full((size, size), FORBIDDEN, dtype=np.int64)
    dur = np.full((size, size), FORBIDDEN, dtype=np.int64)
    dist[:s, :k], dur[:s, :k] = _cm(geo.sn), geo.t_sn[d]
    dist[:s, k:], dur[:s, k:] = _cm(geo.st), geo.t_st[d]
    dist[k:, :k], dur[k:, :k] = _cm(geo.tn), geo.t_tn[d]
    ok = geo.checked
    dist[k:, k:] = np.where(ok, _cm(geo.tt), FORBIDDEN)
    dur[k:, k:] = np.where(ok, geo.t_tt[d], FORBIDDEN)
    np.fill_diagonal(dist, 0)
    np.fill_diagonal(dur, 0)
    return dist, dur


def routing_data(
    mission: Mission, geo: Geometry, drones: tuple[int, ...], limit: int
) -> ProblemData:
    """The PyVRP instance of the drones `drones` with every drone back by `limit` periods."""
    k = len(geo.node_names)
    locations = [Location(0, 0, name=nm) for nm in geo.node_names]
    locations += [Location(0, 0, name=nm) for nm in geo.target_names]
    depots = [
        Depot(i, service_duration=geo.refill if i < geo.n_stations else 0, name=nm)
        for i, nm in enumerate(geo.node_names)
    ]
    clients = [
        Client(k + j, delivery=[1], service_duration=geo.install, name=nm)
        for j, nm in enumerate(geo.target_names)
    ]
    stations = list(range(geo.n_stations))
    vehicles = [
        VehicleType(
            1,
            capacity=[int(geo.capacity[d])],
            start_depot=int(geo.start[d]),
            end_depot=int(geo.home[d]),
            reload_depots=stations,
            shift_duration=max(0, limit - int(geo.ready[d])) + geo.refill,
            profile=p,
            name=mission.drones[d].name,
        )
        for p, d in enumerate(drones)
    ]
    mats = [_matrices(geo, d) for d in drones]
    dists: list[Any] = [m[0] for m in mats]
    durs: list[Any] = [m[1] for m in mats]
    return ProblemData(locations, clients, depots, vehicles, dists, durs)


def _trips(sol: Solution, geo: Geometry, drones: tuple[int, ...]) -> tuple[tuple[Trip, ...], ...]:
    """Sorties per mission drone of a PyVRP solution; an idle drone whose home is not its
    start station ferries there."""
    per: list[tuple[Trip, ...]] = [() for _ in range(geo.start.shape[0])]
    for route in sol.routes():
        d = drones[route.vehicle_type()]
        out: list[Trip] = []
        at: int | None = None
        seq: list[int] = []
        for act in route.schedule():
            if act.is_depot():
                if at is not None and (seq or at != act.idx):
                    out.append(Trip(at, tuple(seq), int(act.idx)))
                at, seq = int(act.idx), []
            else:
                seq.append(int(act.idx))
        per[d] = tuple(out)
    for d in range(len(per)):
        if not per[d] and int(geo.start[d]) != int(geo.home[d]):
            per[d] = (Trip(int(geo.start[d]), (), int(geo.home[d])),)
    return tuple(per)


def search(
    mission: Mission,
    geo: Geometry,
    drones: tuple[int, ...],
    limit: int,
    stop: StoppingCriterion,
) -> Routes | None:
    """One PyVRP search stopped by `stop`; the routes when its best plan is feasible."""
    if not drones:
        return None
    data = routing_data(mission, geo, drones, limit)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # PyVRP warns when its penalties saturate
        res = solve(data, stop=stop, seed=SEED, display=False, collect_stats=False)
    if not res.best.is_feasible():
        return None
    return Routes(_trips(res.best, geo, drones), bool(getattr(stop, "timed_out", False)))


def finish(geo: Geometry, pool: TripPool, chosen: tuple[tuple[int, ...], ...]) -> int:
    """Makespan (periods) of the pool trips `chosen` per drone: ready time, trips and the
    refills between them."""
    out = 0
    for d, per in enumerate(chosen):
        if per:
            work = sum(int(pool.time[d, r]) + geo.refill for r in per) - geo.refill
            out = max(out, int(geo.ready[d]) + work)
    return out


def as_columns(
    pool: TripPool, geo: Geometry, routes: Routes
) -> tuple[TripPool, tuple[tuple[int, ...], ...]]:
    """The pool with the routes' trips it lacks appended, and the routes as pool indices
    per drone."""
    index: dict[tuple[int, tuple[int, ...], int], int] = {}
    for r, (s, e, row) in enumerate(
        zip(pool.start.tolist(), pool.end.tolist(), pool.targets.tolist(), strict=True)
    ):
        index.setdefault((s, tuple(j for j in row if j >= 0), e), r)
    new: list[Trip] = []
    for per in routes.trips:
        for t in per:
            key = (t.start, t.targets, t.end)
            if key not in index:
                index[key] = len(pool) + len(new)
                new.append(t)
    chosen = tuple(
        tuple(sorted(index[(t.start, t.targets, t.end)] for t in per)) for per in routes.trips
    )
    if not new:
        return pool, chosen
    width = max(pool.targets.shape[1], max(len(t.targets) for t in new))
    tg = np.full((len(new), width), -1, dtype=np.int64)
    for i, t in enumerate(new):
        tg[i, : len(t.targets)] = t.targets
    old = np.full((len(pool), width), -1, dtype=np.int64)
    old[:, : pool.targets.shape[1]] = pool.targets
    st = np.array([t.start for t in new], dtype=np.int64)
    en = np.array([t.end for t in new], dtype=np.int64)
    dist = np.array([trip_length(geo, t) for t in new], dtype=np.float64)
    grown = TripPool(
        np.vstack([old, tg]),
        np.concatenate([pool.size, (tg >= 0).sum(axis=1).astype(np.int64)]),
        np.concatenate([pool.start, st]),
        np.concatenate([pool.end, en]),
        np.concatenate([pool.dist, dist]),
        np.hstack([pool.time, trip_times(geo, tg, st, en)]),
        pool.complete,
    )
    return grown, chosen


def trip_length(geo: Geometry, t: Trip) -> float:
    """Metres of a trip with targets, centre to centre (as the pool measures)."""
    out = float(geo.st[t.start, t.targets[0]]) + float(geo.tn[t.targets[-1], t.end])
    for a, b in itertools.pairwise(t.targets):
        out += float(geo.tt[a, b])
    return out


def trip_time(geo: Geometry, d: int, t: Trip) -> int:
    """Periods of a trip for drone d: legs and one install per target (as `trip_times`)."""
    if not t.targets:
        return int(geo.t_sn[d][t.start, t.end])
    out = int(geo.t_st[d][t.start, t.targets[0]]) + int(geo.t_tn[d][t.targets[-1], t.end])
    for a, b in itertools.pairwise(t.targets):
        out += int(geo.t_tt[d][a, b])
    return out + geo.install * len(t.targets)


def drone_finish(geo: Geometry, routes: Routes, d: int) -> int:
    """When drone d lands for the last time (periods): its ready time, trips and the refills
    between them (0 when it does not fly)."""
    per = routes.trips[d]
    if not per:
        return 0
    work = sum(trip_time(geo, d, t) for t in per) + geo.refill * (len(per) - 1)
    return int(geo.ready[d]) + work


def makespan(geo: Geometry, routes: Routes) -> int:
    """Makespan (periods) of routes."""
    return max((drone_finish(geo, routes, d) for d in range(len(routes.trips))), default=0)


def distance(geo: Geometry, routes: Routes) -> float:
    """Metres flown by routes, centre to centre (the distance objective)."""
    return sum(
        trip_length(geo, t) if t.targets else float(geo.sn[t.start, t.end])
        for per in routes.trips
        for t in per
    )


def heuristic(
    mission: Mission,
    geo: Geometry,
    drones: tuple[int, ...],
    deadline: float,
    floor: int = 0,
    objective: ObjectiveKind | None = None,
) -> Routes | None:
    """The heuristic's plan for the objective (the mission's by default) within
    `geo.horizon`: least distance, or least makespan found by bisecting the shift limit down
    from the horizon's plan to `floor` (a lower bound, periods)."""
    budget = Budget.for_size(len(geo.target_names), deadline)
    kind = mission.objective.kind if objective is None else objective
    if kind is not ObjectiveKind.MAKESPAN:
        return search(mission, geo, drones, geo.horizon, _Stop(budget))
    probe = Budget(max(500, budget.iterations // 2), budget.stall, deadline)
    best = search(mission, geo, drones, geo.horizon, _Stop(budget, first_feasible=True))
    if best is None:
        return None
    return _bisect(
        mission, geo, drones, best, floor, lambda: _Stop(probe, first_feasible=True), deadline
    )


BISECT_TOLERANCE = 0.005
"""Bisection of the shift limit stops when its interval is within this share of the best
makespan (or one period)."""


def _bisect(
    mission: Mission,
    geo: Geometry,
    drones: tuple[int, ...],
    best: Routes,
    floor: int,
    stops: Callable[[], StoppingCriterion],
    deadline: float,
) -> Routes:
    """Bisect the shift limit between `floor` and the makespan of `best`, each probe
    stopped by a fresh `stops()`; the plan of least makespan (then distance) found."""
    hi = makespan(geo, best)
    lo = min(floor, hi)
    limited = best.limited
    while hi - lo > max(1, int(BISECT_TOLERANCE * hi)) and time.monotonic() < deadline:
        mid = (lo + hi) // 2
        found = search(mission, geo, drones, mid, stops())
        if found is None:
            lo = mid
            continue
        limited |= found.limited
        span = makespan(geo, found)
        if span < hi or (span == hi and distance(geo, found) < distance(geo, best)):
            best, hi = found, span
        else:
            lo = mid
    return Routes(best.trips, limited or time.monotonic() >= deadline)


def pyvrp_alone(mission: Mission, seconds: float) -> float | None:
    """PyVRP alone on the stage's legs within a wall budget of `seconds`: the objective of
    its best plan within the horizon (metres of distance, or seconds of makespan), None when
    it found none. The benchmark's peer: a wall-clock search, not the stage's."""
    from missionc.assign.trips import geometry

    geo = geometry(mission)
    drones = fleet(mission, reserves=False)
    routes = _timed(mission, geo, drones, seconds)
    if routes is None and len(drones) < len(mission.drones):
        drones = fleet(mission, reserves=True)
        routes = _timed(mission, geo, drones, seconds)
    if routes is None:
        return None
    if mission.objective.kind is not ObjectiveKind.MAKESPAN:
        return distance(geo, routes)
    return makespan(geo, routes) * mission.timing.period


def _timed(
    mission: Mission, geo: Geometry, drones: tuple[int, ...], seconds: float
) -> Routes | None:
    """The wall-clock peer: one search of `seconds` for distance; for makespan a quarter of
    them for the horizon's plan, then bisection probes of an eighth each."""
    if mission.objective.kind is not ObjectiveKind.MAKESPAN:
        return search(mission, geo, drones, geo.horizon, MaxRuntime(seconds))
    deadline = time.monotonic() + seconds
    best = search(mission, geo, drones, geo.horizon, MaxRuntime(seconds / 4))
    if best is None:
        return None
    return _bisect(mission, geo, drones, best, 0, lambda: MaxRuntime(seconds / 8), deadline)
