"""From the trips chosen per drone to the timed Plan IR.

Input: the Mission, its `Geometry`, the pool (with ferries) and the master's chosen trips
per drone. Output: the `DronePlan`s: each drone's trips ordered into a chain of sorties from
its start station to its home (an Eulerian path of its trip multigraph, built with
Hierholzer's algorithm; edges taken in line order, then by index, for determinism), timed in
whole periods: take off at the end of the previous refill (the drone's ready time, 0 by
default, for the first), fly each
leg in its rounded leg time, hold each target for T_ins, land, refill for T_rs when another
sortie follows.
"""

from __future__ import annotations

import numpy as np

from missionc.assign.trips import Geometry, TripPool
from missionc.ir.mission import Mission
from missionc.ir.plan import DronePlan, Sortie, Visit


def chain(
    geo: Geometry, pool: TripPool, trips: tuple[int, ...], start: int, home: int
) -> list[int]:
    """Order the trips of one drone into a walk start → home using every trip once."""
    if not trips:
        return []

    def key(r: int) -> tuple[int, int]:
        tg = pool.targets[r]
        ranks = [int(geo.rank[j]) for j in tg if j >= 0]
        return (min(ranks) if ranks else 1 << 30, r)

    out_edges: dict[int, list[int]] = {}
    for r in sorted(trips, key=key, reverse=True):
        out_edges.setdefault(int(pool.start[r]), []).append(r)
    stack: list[tuple[int, int | None]] = [(start, None)]
    path: list[int] = []
    while stack:
        node, via = stack[-1]
        edges = out_edges.get(node)
        if edges:
            r = edges.pop()
            stack.append((int(pool.end[r]), r))
        else:
            stack.pop()
            if via is not None:
                path.append(via)
    path.reverse()
    if len(path) != len(trips) or (path and int(pool.end[path[-1]]) != home):
        raise ValueError("the sorties of a drone do not chain from its start to its home")
    return path


def drone_plans(
    mission: Mission, geo: Geometry, pool: TripPool, chosen: tuple[tuple[int, ...], ...]
) -> tuple[DronePlan, ...]:
    """Timed sorties of every drone (mission order)."""
    period = mission.timing.period
    plans: list[DronePlan] = []
    for d, drone in enumerate(mission.drones):
        order = chain(
            geo, pool, chosen[d] if d < len(chosen) else (), int(geo.start[d]), int(geo.home[d])
        )
        t = int(geo.ready[d])
        sorties: list[Sortie] = []
        for k, r in enumerate(order):
            s, e = int(pool.start[r]), int(pool.end[r])
            tg = [int(j) for j in pool.targets[r] if j >= 0]
            takeoff = t
            first_flight = k == 0 and s == int(geo.start[d])
            visits: list[Visit] = []
            if tg:
                length = float(geo.pad_st[d, tg[0]] if first_flight else geo.st[s, tg[0]])
                t += int(geo.t_st[d][s, tg[0]])
                for i, j in enumerate(tg):
                    if i:
                        length += float(geo.tt[tg[i - 1], j])
                        t += int(geo.t_tt[d][tg[i - 1], j])
                    visits.append(
                        Visit(geo.target_names[j], t * period, (t + geo.install) * period)
                    )
                    t += geo.install
                length += float(geo.tn[tg[-1], e])
                t += int(geo.t_tn[d][tg[-1], e])
            else:
                length = float(geo.pad_sn[d, e] if first_flight else geo.sn[s, e])
                t += int(geo.t_sn[d][s, e])
            if t - takeoff != int(pool.time[d, r]):
                raise ValueError("sortie time differs from the time the assignment used")
            land = t
            if k + 1 < len(order):
                t += geo.refill
            sorties.append(
                Sortie(
                    drone=drone.name,
                    index=k,
                    start_station=geo.node_names[s],
                    end_station=geo.node_names[e],
                    takeoff=takeoff * period,
                    land=land * period,
                    refill_end=t * period,
                    visits=tuple(visits),
                    length=length,
                )
            )
        plans.append(DronePlan(drone.name, drone.start, drone.home, tuple(sorties)))
    return tuple(plans)


def total_length(plans: tuple[DronePlan, ...]) -> float:
    return float(np.sum([p.length for p in plans])) if plans else 0.0
