"""Lower bounds of the real assignment problem, not only of the candidate trips.

Input: a master `Layout`, the optimal row duals `y` of its LP over some columns and that LP's
value. Output: a bound on the LP over *every* trip a drone could fly (any subset of at most
its capacity, any order, between any stations), hence on every plan:

    z_LP(all trips) ≥ z_LP(columns) + Σ_d K_d · min(0, min_r rc_{r,d})

(the Lagrangian bound of column generation), with K_d the most sorties drone d can fly in
the horizon and the least reduced cost found by a dynamic programme over target sequences of
at most `capacity` targets that may repeat a target (q-routes: a relaxation, so its minimum
is at most the elementary one). Its costs are bounded from below where the model's are not
additive: a capacity cut's dual counts once per target in its window, and a leg between
targets not tested against the obstacles has its straight length and time (no longer than
any detour). A layout with `time_cost` (trip time plus refill, the fleet's least work)
prices the same way with times as costs. Layouts with a balance bound get no bound (None).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from missionc.assign.columns import ART_COST, Layout
from missionc.assign.incumbent import fleet
from missionc.assign.master import column_generation
from missionc.assign.trips import Geometry, TripPool
from missionc.assign.twostage import selection_layout
from missionc.ir.mission import Mission

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

SAFETY = 1e-6
"""Subtracted from every bound: the LP's float noise must not make a bound too high."""


def lagrangian_bound(
    layout: Layout, y: FloatArray, lp_value: float, geo: Geometry, fleet: tuple[int, ...]
) -> float | None:
    """The bound above, or None where it does not apply. `geo` is the mission's geometry;
    `fleet` names the mission drones an aggregated layout (one pseudo-drone, `supply` set)
    stands for; a per-drone layout's drone d is mission drone d."""
    if layout.balance is not None or not np.isfinite(lp_value):
        return None
    total = lp_value
    for d in range(layout.n_drones):
        members = fleet if layout.supply is not None else (d,)
        horizon = geo.horizon if layout.supply is not None else layout.geo.horizon
        rc = _least_reduced_cost(layout, y, d, geo, members)
        if rc is None:
            return None
        if rc < 0.0:
            total += _most_trips(geo, members, horizon, layout.n_targets) * rc
    return total - SAFETY


def _alpha(layout: Layout, y: FloatArray, d: int) -> float | None:
    """Dual weight of a trip's periods (span and ready rows); None when positive (the
    straight-leg relaxation then fails)."""
    alpha = float(y[layout.r_span + d])
    ready = layout.ready_row(d)
    if ready is not None:
        alpha += float(y[ready])
    return None if alpha > 1e-9 else min(alpha, 0.0)


def _least_reduced_cost(
    layout: Layout, y: FloatArray, d: int, geo: Geometry, members: tuple[int, ...]
) -> float | None:
    """Least reduced cost of a target trip of layout drone d over all target sequences of
    at most the members' capacity (0 when it may fly none); None when no bound applies."""
    n = layout.n_targets
    if n == 0 or not members or not (layout.usable[d] & (layout.pool.size > 0)).any():
        return 0.0
    alpha = _alpha(layout, y, d)
    if alpha is None:
        return None
    cap = int(max(geo.capacity[m] for m in members))
    w = 0.0 if layout.makespan or layout.time_cost else 1.0
    tw = (1.0 if layout.time_cost else 0.0) - alpha
    c_st = w * geo.st + tw * np.min([geo.t_st[m] for m in members], axis=0)
    c_tt = w * geo.tt + tw * np.min([geo.t_tt[m] for m in members], axis=0)
    c_tn = w * geo.tn + tw * np.min([geo.t_tn[m] for m in members], axis=0)
    node = -y[:n] + tw * geo.install - _cut_duals(layout, y)
    mu = y[layout.r_flow + d * layout.n_nodes : layout.r_flow + (d + 1) * layout.n_nodes]
    const = float(y[layout.r_used + d]) + tw * geo.refill
    ends = np.zeros(layout.n_nodes, dtype=bool)
    ends[: geo.n_stations] = True
    ends[np.unique(layout.pool.end[layout.usable[d]])] = True
    close = np.min(np.where(ends[None, :], c_tn + mu[None, :], np.inf), axis=1)
    f = np.min(const - mu[: geo.n_stations, None] + c_st, axis=0) + node
    best = float(np.min(f + close))
    for _ in range(cap - 1):
        f = np.min(f[:, None] + c_tt, axis=0) + node
        best = min(best, float(np.min(f + close)))
    return best


def _cut_duals(layout: Layout, y: FloatArray) -> FloatArray:
    """Per target the sum of the (non-negative) duals of the capacity cuts over its rank."""
    out = np.zeros(layout.n_targets)
    rank = layout.geo.rank
    for k, (a, b, _) in enumerate(layout.cuts):
        v = float(y[layout.r_cuts + k])
        if v > 0.0:
            out += np.where((rank >= a) & (rank <= b), v, 0.0)
    return out


def _most_trips(geo: Geometry, members: tuple[int, ...], horizon: int, n_targets: int) -> int:
    """Most target sorties the members can fly within `horizon`, each from its ready time:
    each takes at least its quickest single-target sortie and a refill between two (and
    there are never more sorties than targets)."""
    total = 0
    for m in members:
        quickest = int(np.min(geo.t_st[m].min(axis=0) + geo.install + geo.t_tn[m].min(axis=1)))
        free = max(0, horizon - int(geo.ready[m])) + geo.refill
        total += free // max(1, quickest + geo.refill)
    return int(min(total, n_targets))


def single_sortie(mission: Mission, geo: Geometry, drones: tuple[int, ...]) -> int:
    """The least makespan (periods) of the target farthest from the fleet: its quickest
    sortie by any drone of `drones`, from that drone's ready time."""
    best = 0
    for j in range(len(mission.targets)):
        best = max(
            best,
            min(
                (
                    int(geo.ready[d])
                    + int(geo.t_st[d][:, j].min())
                    + geo.install
                    + int(geo.t_tn[d][j].min())
                    for d in drones
                ),
                default=0,
            ),
        )
    return best


def makespan_bound(
    mission: Mission, geo: Geometry, pool: TripPool, reserves: bool, deadline: float
) -> float:
    """A lower bound on the makespan (periods) of every plan finishing within `geo.horizon`:
    the larger of the farthest target's quickest sortie and the fleet's least total work
    (the aggregated selection LP with trip time plus refill as cost, bounded over every trip)
    shared by its drones from their ready times."""
    drones = fleet(mission, reserves)
    best = float(single_sortie(mission, geo, drones))
    agg = selection_layout(mission, geo, pool, reserves=reserves)
    agg = dataclasses.replace(agg, time_cost=True, cuts=[], cache={})
    _, value, y, _, _ = column_generation(agg, until=deadline)
    work = lagrangian_bound(agg, y, value, geo, drones) if y.shape[0] == agg.n_rows else None
    ready = sorted(int(geo.ready[d]) for d in drones)
    least = degree_bound(geo, drones, in_periods=True)
    if work is not None and work < ART_COST * 0.5:
        least = max(least, work)
    if ready:
        best = max(best, share_bound(least, geo.refill, ready))
    return best


def degree_bound(geo: Geometry, drones: tuple[int, ...], *, in_periods: bool) -> float:
    """The least total distance (metres) or work (periods, with installs and a refill per
    sortie) of any plan, from leg minima alone: every target is entered once and left once,
    and every sortie has a first and a last leg. With each leg counted half at either end,

        total = ½ Σ_j (in_j + out_j) + ½ Σ_sorties (first + last),

    and there are at least ⌈n / capacity⌉ sorties."""
    n = len(geo.target_names)
    if n == 0 or not drones:
        return 0.0
    if in_periods:
        st = np.min([geo.t_st[d] for d in drones], axis=0).astype(np.float64)
        tt = np.min([geo.t_tt[d] for d in drones], axis=0).astype(np.float64)
        tn = np.min([geo.t_tn[d] for d in drones], axis=0).astype(np.float64)
    else:
        st, tt, tn = geo.st, geo.tt.copy(), geo.tn
    tt = tt.copy()
    np.fill_diagonal(tt, np.inf)
    enter = np.minimum(st.min(axis=0), tt.min(axis=0)) if n > 1 else st.min(axis=0)
    leave = np.minimum(tn.min(axis=1), tt.min(axis=1)) if n > 1 else tn.min(axis=1)
    sorties = -(-n // int(max(geo.capacity[d] for d in drones)))
    ends = 0.5 * (float(st.min()) + float(tn.min()))
    total = 0.5 * float(np.sum(enter + leave)) + sorties * ends
    if in_periods:
        total += n * geo.install + sorties * geo.refill
    return total - SAFETY


def share_bound(work: float, refill: int, ready: list[int]) -> float:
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
