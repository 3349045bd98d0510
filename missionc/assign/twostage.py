"""Two-stage assignment for large missions (METHOD.md): select trips, then give them to drones.

Input: Mission, Geometry, pool (with ferries). Output: layouts for
1. selection: one aggregated "fleet" that may fly any trip (the quickest drone's time, the
   largest capacity), with the fleet's net station supply as flow and the fleet's total
   working time (each drone from its ready time) as its horizon. Its optimum is a lower
   bound on the total distance of any plan (every plan projects onto a selection of the
   same distance), without the symmetry of identical drones;
2. assignment: the per-drone master restricted to the selected target sets (between any
   stations) and the ferries.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from missionc.assign.columns import Layout
from missionc.assign.trips import Geometry, TripPool
from missionc.ir.mission import DroneRole, Mission


def selection_layout(mission: Mission, geo: Geometry, pool: TripPool, *, reserves: bool) -> Layout:
    """The aggregated trip-selection model (distance objective)."""
    fleet = [d for d, dr in enumerate(mission.drones) if dr.role is DroneRole.ACTIVE or reserves]
    n_nodes = len(geo.node_names)
    supply = np.zeros((1, n_nodes))
    for d in range(len(mission.drones)):
        supply[0, geo.start[d]] += 1.0
        supply[0, geo.home[d]] -= 1.0
    cap = max(mission.drones[d].capacity for d in fleet) if fleet else 0
    homes = {int(geo.home[d]) for d in range(len(mission.drones))}
    agg_time = pool.time[fleet].min(axis=0, keepdims=True) if fleet else pool.time[:1]
    agg_pool = dataclasses.replace(pool, time=agg_time)
    horizon = len(fleet) * geo.horizon + max(0, len(fleet) - 1) * geo.refill
    horizon -= sum(int(geo.ready[d]) for d in fleet)
    agg_geo = dataclasses.replace(geo, horizon=int(horizon), start=geo.start[:1], home=geo.home[:1])
    usable = (pool.size <= cap) & ((pool.end < geo.n_stations) | np.isin(pool.end, sorted(homes)))
    return Layout(
        pool=agg_pool,
        geo=agg_geo,
        n_targets=len(mission.targets),
        n_drones=1,
        n_nodes=n_nodes,
        makespan=False,
        period=mission.timing.period,
        balance=None,
        active=(0,),
        usable=usable[None, :],
        supply=supply,
        connect=False,
    )


def subpool(pool: TripPool, trips: tuple[int, ...]) -> tuple[TripPool, np.ndarray]:
    """The pool restricted to every trip over the same target set as one of `trips` (any
    stations, any kept order) and every ferry; also the kept indices. The stations of a
    selected set stay free so that drones can move between stations while they work."""
    srt = np.sort(np.where(pool.targets >= 0, pool.targets, np.iinfo(np.int64).max), axis=1)
    wanted = {tuple(srt[r].tolist()) for r in trips}
    same = np.array([tuple(row) in wanted for row in srt.tolist()], dtype=bool)
    keep = np.nonzero(same | (pool.size == 0))[0]
    sub = TripPool(
        pool.targets[keep],
        pool.size[keep],
        pool.start[keep],
        pool.end[keep],
        pool.dist[keep],
        pool.time[:, keep],
        pool.complete,
    )
    return sub, keep


def greedy_selection(geo: Geometry, pool: TripPool, cap: int) -> tuple[int, ...] | None:
    """A feasible selection without a solver: the targets in line order cut into runs of
    `cap`, each flown as the shortest round trip over exactly that run (None when the pool
    lacks one)."""
    if cap < 1:
        return None
    by_rank = np.argsort(geo.rank, kind="stable")
    srt = np.sort(np.where(pool.targets >= 0, pool.targets, np.iinfo(np.int64).max), axis=1)
    best: dict[tuple[int, ...], int] = {}
    for r in np.nonzero((pool.size > 0) & (pool.start == pool.end))[0].tolist():
        key = tuple(x for x in srt[r].tolist() if x != np.iinfo(np.int64).max)
        if key not in best or pool.dist[r] < pool.dist[best[key]] - 1e-12:
            best[key] = r
    out: list[int] = []
    for k in range(0, len(by_rank), cap):
        key = tuple(sorted(int(j) for j in by_rank[k : k + cap]))
        if key not in best:
            return None
        out.append(best[key])
    return tuple(out)


def list_schedule(
    mission: Mission, geo: Geometry, pool: TripPool, trips: tuple[int, ...], *, reserves: bool
) -> tuple[tuple[int, ...], ...] | None:
    """A feasible assignment without a solver: trips longest first, each to the drone that
    would finish it (and get home) earliest, from its ready time, ferrying between stations
    when the trip starts elsewhere. None when the horizon is exceeded."""
    n_drones = len(mission.drones)
    ferry: dict[tuple[int, int], int] = {}
    for r in np.nonzero(pool.size == 0)[0].tolist():
        ferry.setdefault((int(pool.start[r]), int(pool.end[r])), r)
    load = [int(r) for r in geo.ready]
    here = [int(x) for x in geo.start]
    per: list[list[int]] = [[] for _ in range(n_drones)]

    def hop(d: int, a: int, b: int) -> int:
        return 0 if a == b else int(pool.time[d, ferry[(a, b)]]) + geo.refill

    order = sorted(trips, key=lambda r: (-int(pool.time[:, r].min()), r))
    for r in order:
        s, e = int(pool.start[r]), int(pool.end[r])
        best: tuple[int, int, int] | None = None
        for d, dr in enumerate(mission.drones):
            if dr.role is not DroneRole.ACTIVE and not reserves:
                continue
            if dr.capacity < int(pool.size[r]) or ((here[d], s) not in ferry and here[d] != s):
                continue
            home = int(geo.home[d])
            if e != home and (e, home) not in ferry:
                continue
            done = load[d] + hop(d, here[d], s) + int(pool.time[d, r]) + geo.refill
            finish = done + hop(d, e, home)
            if best is None or (finish, d) < (best[0], best[1]):
                best = (finish, d, done)
        if best is None:
            return None
        _, d, done = best
        if here[d] != s:
            per[d].append(ferry[(here[d], s)])
        per[d].append(r)
        load[d], here[d] = done, e
    for d in range(n_drones):
        home = int(geo.home[d])
        if here[d] != home:
            per[d].append(ferry[(here[d], home)])
            load[d] += hop(d, here[d], home)
        if per[d] and load[d] - geo.refill > geo.horizon:
            return None
    return tuple(tuple(sorted(p)) for p in per)
