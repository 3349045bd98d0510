"""Candidate trips (the columns of the set-partitioning model) and the leg data they use.

Input: a Mission. Output: a `Geometry` (nodes, leg lengths and per-drone leg times in
periods) and a `TripPool`: every trip (start station, ≤ capacity targets in their best
order(s), end node) of bounded spatial extent, as numpy arrays.

Nodes are the stations followed by the home regions; a trip starts at a station and ends
at a station or at a home region. Targets are ranked along the line (`line_index`, else the
projection on the principal axis, ties by name). When the number of target subsets of size
≤ capacity is small every subset is enumerated; otherwise only subsets within a window of
consecutive ranks (the largest window that keeps the pool within `SUBSET_BUDGET`), and each
subset only between its `NEAR_STATIONS` nearest stations. Orders: all permutations up to
`MAX_PERMUTED` targets (the best one for distance, or every (time, distance)-Pareto order for
the makespan objective); longer trips use the ranked order and its reverse.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.assign.legs import LegTable, leg_table, mission_obstacles, periods
from missionc.ir.mission import Mission, ObjectiveKind
from missionc.vehicle.takeoff_landing import climb_periods, climb_top, flare_periods, flare_top

IntArray = NDArray[np.int64]
FloatArray = NDArray[np.float64]

SUBSET_BUDGET = 40_000
NEAR_STATIONS = 2
MAX_PERMUTED = 6


@dataclass(frozen=True, slots=True)
class Geometry:
    """Leg data. Node k < n_stations is station k, else home region k − n_stations.

    Lengths (metres, take-off from the station centre): `st` station→target (S, n), `tt`
    (n, n), `tn` target→node (n, K), `sn` station→node (S, K). Per drone d the same four in
    periods (`t_st[d]` ...), where legs leaving the drone's start station take the longer of
    the leg from the centre and from the drone's pad. A leg leaving a station leaves room for
    the vertical take-off climb and a leg reaching a node for the landing flare, as the
    trajectory stage flies them (`missionc.vehicle.takeoff_landing.climb_periods`,
    `flare_periods`): it takes at least those periods plus the fastest flight (`fastest_time`;
    over the top, of the leg's summed per-axis travel) from the column's top to the flare's
    start, and one period more.
    `pad_st` (D, n) and `pad_sn` (D, K) are the lengths of first take-offs from the pads.
    `ready` (D,) is each drone's earliest first take-off in periods (its `available_from`
    rounded up). `checked` (n, n) marks the target-to-target legs tested against the
    obstacles (ranks closer than the trip window: each costs a detour search, about 6 ms
    where it crosses a box); the others keep their straight length and must not be flown."""

    node_names: tuple[str, ...]
    n_stations: int
    target_names: tuple[str, ...]
    rank: IntArray
    st: FloatArray
    tt: FloatArray
    tn: FloatArray
    sn: FloatArray
    pad_st: FloatArray
    pad_sn: FloatArray
    t_st: IntArray
    t_tt: IntArray
    t_tn: IntArray
    t_sn: IntArray
    install: int
    refill: int
    horizon: int
    start: IntArray
    home: IntArray
    capacity: IntArray
    tables: tuple[LegTable, ...]
    ready: IntArray
    checked: NDArray[np.bool_]


def _rank(mission: Mission, centres: FloatArray) -> IntArray:
    """Position of each target along the line (0 … n−1)."""
    n = len(mission.targets)
    names = [t.name for t in mission.targets]
    if n and all(t.line_index is not None for t in mission.targets):
        keys: list[tuple[float, str]] = [
            (float(t.line_index or 0), t.name) for t in mission.targets
        ]
    elif n > 1:
        c = centres - centres.mean(axis=0)
        _, _, vt = np.linalg.svd(c[:, :2], full_matrices=False)
        axis = vt[0] if vt[0][np.argmax(np.abs(vt[0]))] > 0 else -vt[0]
        proj = c[:, :2] @ axis
        keys = [(round(float(p), 6), nm) for p, nm in zip(proj, names, strict=True)]
    else:
        keys = [(0.0, nm) for nm in names]
    order = sorted(range(n), key=lambda i: keys[i])
    rank = np.empty(n, dtype=np.int64)
    rank[np.array(order, dtype=np.int64)] = np.arange(n)
    return rank


def _column_times(
    tab: LegTable,
    v: FloatArray,
    a: FloatArray,
    period: float,
    climb: tuple[float, int],
    flare: tuple[float, int],
) -> IntArray:
    """Leg times of `tab` in periods: the estimate, but with a take-off climb (height, periods;
    height 0 for none) and a landing flare, at least their periods plus the fastest flight
    between the column's top and the flare's start (`LegTable.times` with `fastest`: on a
    leg over the top, of its summed per-axis travel, as the NLP flies it with its corners
    blended), and one period more."""
    est = tab.times(v, a, period)
    if not (climb[0] or flare[0]):
        return est
    rest = tab.times(v, a, period, rise=climb[0], drop=flare[0], fastest=True)
    cols = (climb[1] if climb[0] else 0) + (flare[1] if flare[0] else 0)
    return np.asarray(np.maximum(est, cols + rest + 1), dtype=np.int64)


def geometry(mission: Mission) -> Geometry:
    """All leg lengths and per-drone leg times of a mission."""
    obs = mission_obstacles(mission)
    stations = np.array([s.box.center for s in mission.stations], dtype=np.float64).reshape(-1, 3)
    homes = np.array([h.box.center for h in mission.homes], dtype=np.float64).reshape(-1, 3)
    nodes = np.vstack([stations, homes])
    targets = np.array([t.box.center for t in mission.targets], dtype=np.float64).reshape(-1, 3)
    pads = np.array([d.pad for d in mission.drones], dtype=np.float64).reshape(-1, 3)
    st_tab = leg_table(stations, targets, obs)
    rank = _rank(mission, targets)
    cap = max((d.capacity for d in mission.drones), default=1)
    w = _window(len(mission.targets), min(cap, len(mission.targets))) if len(targets) else 0
    checked = np.abs(rank[:, None] - rank[None, :]) < max(w, 1)
    tt_tab = leg_table(targets, targets, obs, checked)
    tn_tab = leg_table(targets, nodes, obs)
    sn_tab = leg_table(stations, nodes, obs)
    pt_tab = leg_table(pads, targets, obs)
    pn_tab = leg_table(pads, nodes, obs)
    names = [s.name for s in mission.stations] + [h.name for h in mission.homes]
    index = {nm: k for k, nm in enumerate(names)}
    start = np.array([index[d.start] for d in mission.drones], dtype=np.int64)
    home = np.array([index[d.home] for d in mission.drones], dtype=np.int64)
    tm = mission.timing

    rise, drop = climb_top(mission), flare_top(mission)
    t_st, t_tt, t_tn, t_sn = [], [], [], []
    for k, d in enumerate(mission.drones):
        v = np.array(d.v_max, dtype=np.float64)
        a = np.array(d.a_max, dtype=np.float64)
        up, down = climb_periods(mission, d), flare_periods(mission, d)

        no_climb, no_flare, climb, flare = (0.0, up), (0.0, down), (rise, up), (drop, down)
        st = _column_times(st_tab, v, a, tm.period, climb, no_flare)
        sn = _column_times(sn_tab, v, a, tm.period, climb, flare)
        s0 = int(start[k])
        st[s0] = np.maximum(st[s0], _column_times(pt_tab, v, a, tm.period, climb, no_flare)[k])
        sn[s0] = np.maximum(sn[s0], _column_times(pn_tab, v, a, tm.period, climb, flare)[k])
        t_st.append(st)
        t_sn.append(sn)
        t_tt.append(tt_tab.times(v, a, tm.period))
        t_tn.append(_column_times(tn_tab, v, a, tm.period, no_climb, flare))
    n_drones = len(mission.drones)
    return Geometry(
        node_names=tuple(names),
        n_stations=len(mission.stations),
        target_names=tuple(t.name for t in mission.targets),
        rank=rank,
        st=st_tab.length,
        tt=tt_tab.length,
        tn=tn_tab.length,
        sn=sn_tab.length,
        pad_st=pt_tab.length,
        pad_sn=pn_tab.length,
        t_st=np.array(t_st, dtype=np.int64).reshape(n_drones, *st_tab.length.shape),
        t_tt=np.array(t_tt, dtype=np.int64).reshape(n_drones, *tt_tab.length.shape),
        t_tn=np.array(t_tn, dtype=np.int64).reshape(n_drones, *tn_tab.length.shape),
        t_sn=np.array(t_sn, dtype=np.int64).reshape(n_drones, *sn_tab.length.shape),
        install=int(periods(tm.t_install, tm.period)),
        refill=int(periods(tm.t_refill, tm.period)),
        horizon=math.floor(tm.horizon / tm.period + 1e-9),
        start=start,
        home=home,
        capacity=np.array([d.capacity for d in mission.drones], dtype=np.int64),
        tables=(st_tab, tt_tab, tn_tab, sn_tab, pt_tab, pn_tab),
        ready=np.array(
            [math.ceil(d.available_from / tm.period - 1e-9) for d in mission.drones],
            dtype=np.int64,
        ),
        checked=checked,
    )


@dataclass(frozen=True, slots=True)
class TripPool:
    """Columns. `targets` (m, width) target indices in flying order, −1 padded; `size`,
    `start` (station), `end` (node), `dist` (metres from and to the centres), and per
    drone `time` (D, m) in periods: legs plus one install dwell per target (no refill).
    `complete` is True when every subset of size ≤ capacity was enumerated."""

    targets: IntArray
    size: IntArray
    start: IntArray
    end: IntArray
    dist: FloatArray
    time: IntArray
    complete: bool

    def __len__(self) -> int:
        return int(self.size.shape[0])


def _window(n: int, cap: int) -> int:
    """Rank window of the subsets: n when all subsets fit the budget, else the largest w
    such that n anchors × subsets of the next w − 1 ranks fit it."""
    if sum(math.comb(n, k) for k in range(1, cap + 1)) <= SUBSET_BUDGET:
        return n
    w = cap
    while w < n and n * sum(math.comb(w, k) for k in range(cap)) <= SUBSET_BUDGET:
        w += 1
    return w


def _subsets(n: int, k: int, w: int) -> IntArray:
    """(m, k) rank tuples, increasing, with max − min < w."""
    if w >= n:
        combos = list(itertools.combinations(range(n), k))
        return np.array(combos, dtype=np.int64).reshape(-1, k)
    rest = list(itertools.combinations(range(1, w), k - 1))
    offs = np.zeros((len(rest), k), dtype=np.int64)
    if k > 1:
        offs[:, 1:] = np.array(rest, dtype=np.int64)
    out = (np.arange(n, dtype=np.int64)[:, None, None] + offs[None]).reshape(-1, k)
    return out[out[:, -1] < n]


def _pareto(time: FloatArray, dist: FloatArray) -> NDArray[np.bool_]:
    """(m, P) mask of the orders no other order of the row beats in both time and dist."""
    idx = np.lexsort((dist, time), axis=-1)
    ds = np.take_along_axis(dist, idx, axis=1)
    prev = np.minimum.accumulate(ds, axis=1)
    prev = np.hstack([np.full((ds.shape[0], 1), np.inf), prev[:, :-1]])
    keep_sorted = ds < prev - 1e-9
    keep = np.zeros_like(keep_sorted)
    np.put_along_axis(keep, idx, keep_sorted, axis=1)
    return keep


def _classes(mission: Mission) -> list[int]:
    """One representative drone index per distinct (v_max, a_max)."""
    seen: dict[tuple[tuple[float, ...], tuple[float, ...]], int] = {}
    for k, d in enumerate(mission.drones):
        seen.setdefault((tuple(d.v_max), tuple(d.a_max)), k)
    return sorted(seen.values())


def trip_pool(mission: Mission, geo: Geometry) -> TripPool:
    """Enumerate the candidate trips of a mission (see the module docstring)."""
    n = len(geo.target_names)
    n_st, n_nodes = geo.n_stations, len(geo.node_names)
    cap = int(geo.capacity.max()) if geo.capacity.size else 0
    cap = min(cap, n)
    w = _window(n, cap) if n else 0
    by_rank = np.argsort(geo.rank, kind="stable")
    reps = _classes(mission)
    makespan = mission.objective.kind is ObjectiveKind.MAKESPAN
    all_stations = w >= n and n_st <= 4
    cols_t: list[IntArray] = []
    cols_s: list[IntArray] = []
    cols_e: list[IntArray] = []
    cols_d: list[FloatArray] = []
    complete = w >= n and all_stations and cap <= MAX_PERMUTED
    for k in range(1, cap + 1):
        subs = by_rank[_subsets(n, k, w)]
        if k <= MAX_PERMUTED:
            perms = np.array(list(itertools.permutations(range(k))), dtype=np.int64)
        else:
            perms = np.array([list(range(k)), list(range(k - 1, -1, -1))], dtype=np.int64)
        chunk = max(1, 2_000_000 // perms.shape[0])
        for c0 in range(0, subs.shape[0], chunk):
            sub = subs[c0 : c0 + chunk]
            seq = sub[:, perms]
            first, last = seq[:, :, 0], seq[:, :, -1]
            inner_d = np.zeros(seq.shape[:2])
            inner_t = np.zeros((len(reps), *seq.shape[:2]))
            for i in range(k - 1):
                inner_d += geo.tt[seq[:, :, i], seq[:, :, i + 1]]
                for c, r in enumerate(reps):
                    inner_t[c] += geo.t_tt[r][seq[:, :, i], seq[:, :, i + 1]]
            if all_stations:
                allowed = np.ones((sub.shape[0], n_st), dtype=bool)
            else:
                score = geo.st[:, sub].mean(axis=2).T
                near = np.argsort(score, axis=1, kind="stable")[:, :NEAR_STATIONS]
                allowed = np.zeros((sub.shape[0], n_st), dtype=bool)
                np.put_along_axis(allowed, near, True, axis=1)
            for s in range(n_st):
                for e in range(n_nodes):
                    rows = allowed[:, s] & (allowed[:, e] if e < n_st else True)
                    if not rows.any():
                        continue
                    dist = geo.st[s][first] + inner_d + geo.tn[:, e][last]
                    times = [
                        geo.t_st[r][s][first] + inner_t[c] + geo.t_tn[r][:, e][last]
                        for c, r in enumerate(reps)
                    ]
                    if makespan:
                        keep = np.zeros(dist.shape, dtype=bool)
                        for t in times:
                            keep |= _pareto(t.astype(np.float64), dist)
                    else:
                        best = np.argmin(dist + 1e-7 * times[0], axis=1)
                        keep = np.zeros(dist.shape, dtype=bool)
                        keep[np.arange(dist.shape[0]), best] = True
                    keep &= rows[:, None]
                    ri, pi = np.nonzero(keep)
                    t = np.full((ri.size, cap), -1, dtype=np.int64)
                    t[:, :k] = seq[ri, pi]
                    cols_t.append(t)
                    cols_s.append(np.full(ri.size, s, dtype=np.int64))
                    cols_e.append(np.full(ri.size, e, dtype=np.int64))
                    cols_d.append(dist[ri, pi])
    if cols_t:
        targets = np.vstack(cols_t)
        start, end = np.concatenate(cols_s), np.concatenate(cols_e)
        dist = np.concatenate(cols_d)
    else:
        targets = np.zeros((0, max(cap, 1)), dtype=np.int64)
        start = end = np.zeros(0, dtype=np.int64)
        dist = np.zeros(0)
    size = (targets >= 0).sum(axis=1).astype(np.int64)
    return TripPool(targets, size, start, end, dist, trip_times(geo, targets, start, end), complete)


def trip_times(geo: Geometry, targets: IntArray, start: IntArray, end: IntArray) -> IntArray:
    """(D, m) flight plus install time of each trip for each drone, in periods."""
    n_drones = geo.t_st.shape[0]
    m = targets.shape[0]
    out = np.zeros((n_drones, m), dtype=np.int64)
    if m == 0:
        return out
    size = (targets >= 0).sum(axis=1)
    first = targets[:, 0]
    last = targets[np.arange(m), np.maximum(size - 1, 0)]
    for d in range(n_drones):
        t = geo.t_st[d][start, first] + geo.t_tn[d][last, end] + size * geo.install
        for i in range(targets.shape[1] - 1):
            a, b = targets[:, i], targets[:, i + 1]
            ok = b >= 0
            t[ok] += geo.t_tt[d][a[ok], b[ok]]
        out[d] = t
    return out
