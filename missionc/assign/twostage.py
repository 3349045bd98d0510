"""Two-stage assignment for large missions (METHOD.md): select trips, then give them to drones.

Input: Mission, Geometry, pool (with ferries). Output: layouts for
1. selection: one aggregated "fleet" that may fly any trip (the quickest drone's time, the
   largest capacity), with the fleet's net station supply as flow and the fleet's total
   working time as its horizon. Its optimum is a lower bound on the total distance of any
   plan (every plan projects onto a selection of the same distance), without the symmetry
   of identical drones;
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
