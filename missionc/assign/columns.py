"""The column/row layout of the assignment master problem (shared by the LP and the MIP).

Input: a `TripPool` (trips, with ferries appended as trips of no target), the `Geometry`
and the objective. Output: a `Layout` that gives, for a set of chosen (trip, drone) pairs,
the sparse matrix, bounds and costs of the master problem, and the reduced costs of every
(trip, drone) pair from row duals.

Rows: cover_j (= 1), flow_{d,node} (out − in = [node = start] − [node = home]),
used_d (w_d − Σ x ≤ 0), span_d (Σ (τ + R) x + (r_d − R) w_d − M ≤ 0), with a balance bound
L_d = Σ dist x and L_d − L_e − σ ≤ balance for active drones d ≠ e, and for each drone with a
ready time r_d > 0 (its first take-off, periods) ready_d (Σ (τ + R) x − (H − r_d + R) w_d ≤ 0):
it works within H − r_d, and w_d = 1 as soon as it flies, so that span_d counts r_d. Drones
ready at 0 have no ready row (w_d = 1 when it flies is then optimal anyway).
Columns: x_{r,d} binary, w_d binary, M ∈ [0, horizon] (periods), L_d ≥ 0, σ ≥ 0, and the
LP-only cover slacks art_j with a large cost.
Objective: Σ dist x (+ penalty σ), or, when `makespan`, the integer M alone (periods): the
makespan objective is lexicographic, M first, then the distance with M fixed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from missionc.assign.trips import Geometry, TripPool

IntArray = NDArray[np.int64]
FloatArray = NDArray[np.float64]

ART_COST = 1e7
BALANCE_PENALTY = 10.0


def with_ferries(pool: TripPool, geo: Geometry) -> TripPool:
    """The pool with one no-target trip per ordered pair (station, other node) appended."""
    n_nodes = len(geo.node_names)
    pairs = [(s, e) for s in range(geo.n_stations) for e in range(n_nodes) if s != e]
    s = np.array([p[0] for p in pairs], dtype=np.int64)
    e = np.array([p[1] for p in pairs], dtype=np.int64)
    width = pool.targets.shape[1]
    tg = np.full((len(pairs), width), -1, dtype=np.int64)
    time = np.zeros((geo.t_st.shape[0], len(pairs)), dtype=np.int64)
    for d in range(geo.t_st.shape[0]):
        time[d] = geo.t_sn[d][s, e] if len(pairs) else 0
    return TripPool(
        np.vstack([pool.targets, tg]),
        np.concatenate([pool.size, np.zeros(len(pairs), dtype=np.int64)]),
        np.concatenate([pool.start, s]),
        np.concatenate([pool.end, e]),
        np.concatenate([pool.dist, geo.sn[s, e] if len(pairs) else np.zeros(0)]),
        np.hstack([pool.time, time]),
        pool.complete,
    )


@dataclass(frozen=True, slots=True)
class Layout:
    """Row and fixed-column indices of the master problem."""

    pool: TripPool
    geo: Geometry
    n_targets: int
    n_drones: int
    n_nodes: int
    makespan: bool
    period: float
    balance: float | None
    active: tuple[int, ...]
    usable: NDArray[np.bool_]
    supply: FloatArray | None = None
    """Flow right-hand sides (drones × nodes); by default [node = start] − [node = home]."""
    time_cost: bool = False
    """Trip cost = its time plus a refill (the fleet's total work), for makespan bounds."""
    connect: bool = True
    """Add connectivity cuts (each drone's sorties chain from its start station)."""
    ready: tuple[int, ...] = ()
    """Per drone its first take-off (periods); empty when every drone is ready at 0."""
    seed: tuple[tuple[int, int], ...] = ()
    """(trip, drone) pairs of a known plan (the heuristic's): always columns of the LP, and
    the MIP's start when `warm_start`."""
    warm_start: bool = True
    """Start the MIP from `seed` (off where the MIP solves to optimality anyway, so that its
    choice among equal plans does not follow the heuristic's: small edits keep plans)."""
    cache: dict[object, NDArray[np.int64] | NDArray[np.bool_]] = field(default_factory=dict)
    cuts: list[tuple[int, int, float]] = field(default_factory=list)
    """Rounded capacity cuts: (first rank, last rank, k): at least k trips touch the targets
    ranked first … last (k = ceil(size / capacity), the paper's h(S))."""

    # rows
    @property
    def r_flow(self) -> int:
        return self.n_targets

    @property
    def r_used(self) -> int:
        return self.r_flow + self.n_drones * self.n_nodes

    @property
    def r_span(self) -> int:
        return self.r_used + self.n_drones

    @property
    def r_len(self) -> int:
        return self.r_span + self.n_drones

    @property
    def bal_pairs(self) -> list[tuple[int, int]]:
        if self.balance is None:
            return []
        return [(a, b) for a in self.active for b in self.active if a != b]

    @property
    def late(self) -> tuple[int, ...]:
        """The drones with a ready time after 0 (each has a ready row)."""
        return tuple(d for d, r in enumerate(self.ready) if r > 0)

    @property
    def r_ready(self) -> int:
        extra = self.n_drones + len(self.bal_pairs) if self.balance is not None else 0
        return self.r_len + extra

    def ready_row(self, d: int) -> int | None:
        """The ready row of drone d (None when it is ready at 0)."""
        if not self.ready:
            return None
        late = self.late
        return self.r_ready + late.index(d) if d in late else None

    def ready_of(self, d: int) -> int:
        return self.ready[d] if self.ready else 0

    @property
    def r_cuts(self) -> int:
        return self.r_ready + len(self.late)

    @property
    def n_rows(self) -> int:
        return self.r_cuts + len(self.cuts)

    def touches(self, a: int, b: int) -> NDArray[np.bool_]:
        """(m,) True for the trips with a target ranked in [a, b] (cached)."""
        key = (a, b)
        if key not in self.cache:
            if "rank" not in self.cache:
                tg = self.pool.targets
                self.cache["rank"] = np.where(tg >= 0, self.geo.rank[np.maximum(tg, 0)], -1)
            rk = self.cache["rank"]
            self.cache[key] = np.asarray(((rk >= a) & (rk <= b)).any(axis=1), dtype=bool)
        return np.asarray(self.cache[key], dtype=bool)

    def row_bounds(self) -> tuple[FloatArray, FloatArray]:
        lo = np.full(self.n_rows, -np.inf)
        hi = np.zeros(self.n_rows)
        lo[: self.n_targets] = 1.0
        hi[: self.n_targets] = 1.0
        b = np.zeros((self.n_drones, self.n_nodes))
        if self.supply is not None:
            b[:] = self.supply
        else:
            for d in range(self.n_drones):
                b[d, self.geo.start[d]] += 1.0
                b[d, self.geo.home[d]] -= 1.0
        lo[self.r_flow : self.r_used] = b.ravel()
        hi[self.r_flow : self.r_used] = b.ravel()
        if self.balance is not None:
            lo[self.r_len : self.r_len + self.n_drones] = 0.0
            hi[self.r_len + self.n_drones : self.r_cuts] = self.balance
        for k, (_, _, rhs) in enumerate(self.cuts):
            lo[self.r_cuts + k] = rhs
            hi[self.r_cuts + k] = np.inf
        return lo, hi

    def cost(self, r: IntArray) -> FloatArray:
        """Costs of trips r: their distance, 0 when minimising the makespan M, or their time
        plus a refill (periods, first drone's times) when `time_cost`."""
        if self.time_cost:
            return np.asarray(self.pool.time[0, r] + self.geo.refill, dtype=np.float64)
        w = 0.0 if self.makespan else 1.0
        return np.asarray(w * self.pool.dist[r], dtype=np.float64)

    def trip_entries(self, r: int, d: int) -> tuple[list[int], list[float]]:
        """Rows and coefficients of column x_{r,d}."""
        p, g = self.pool, self.geo
        rows = [int(j) for j in p.targets[r] if j >= 0]
        vals = [1.0] * len(rows)
        s, e = int(p.start[r]), int(p.end[r])
        if s != e:
            rows += [self.r_flow + d * self.n_nodes + s, self.r_flow + d * self.n_nodes + e]
            vals += [1.0, -1.0]
        rows += [self.r_used + d, self.r_span + d]
        vals += [-1.0, float(p.time[d, r] + g.refill)]
        if self.balance is not None:
            rows.append(self.r_len + d)
            vals.append(-float(p.dist[r]))
        ready = self.ready_row(d)
        if ready is not None:
            rows.append(ready)
            vals.append(float(p.time[d, r] + g.refill))
        ranks = [int(g.rank[j]) for j in p.targets[r] if j >= 0]
        for k, (a, b, _) in enumerate(self.cuts):
            if any(a <= x <= b for x in ranks):
                rows.append(self.r_cuts + k)
                vals.append(1.0)
        return rows, vals

    def fixed_columns(self) -> list[tuple[str, list[int], list[float], float, float, float, bool]]:
        """(name, rows, coefs, cost, lower, upper, integer) of w_d, M, L_d, σ."""
        out: list[tuple[str, list[int], list[float], float, float, float, bool]] = []
        for d in range(self.n_drones):
            rows, vals = [self.r_used + d, self.r_span + d], [1.0, -float(self.geo.refill)]
            ready = self.ready_row(d)
            if ready is not None:
                r_d = self.ready_of(d)
                vals[1] += float(r_d)
                rows.append(ready)
                vals.append(-float(self.geo.horizon - r_d + self.geo.refill))
            out.append((f"w[{d}]", rows, vals, 0.0, 0.0, 1.0, True))
        out.append(
            (
                "M",
                [self.r_span + d for d in range(self.n_drones)],
                [-1.0] * self.n_drones,
                1.0 if self.makespan else 0.0,
                0.0,
                float(self.geo.horizon),
                self.makespan,
            )
        )
        if self.balance is not None:
            base = self.r_len + self.n_drones
            pairs = self.bal_pairs
            for d in range(self.n_drones):
                rows, vals = [self.r_len + d], [1.0]
                for k, (a, b) in enumerate(pairs):
                    if a == d:
                        rows.append(base + k)
                        vals.append(1.0)
                    elif b == d:
                        rows.append(base + k)
                        vals.append(-1.0)
                out.append((f"L[{d}]", rows, vals, 0.0, 0.0, np.inf, False))
            out.append(
                (
                    "sigma",
                    [base + k for k in range(len(pairs))],
                    [-1.0] * len(pairs),
                    BALANCE_PENALTY,
                    0.0,
                    np.inf,
                    False,
                )
            )
        return out

    def reduced_costs(self, d: int, y: FloatArray) -> FloatArray:
        """Reduced cost of x_{r,d} for every trip r, from row duals y (c − Aᵀy)."""
        p, g = self.pool, self.geo
        pi = np.append(y[: self.n_targets], 0.0)
        tg = np.where(p.targets >= 0, p.targets, self.n_targets)
        mu = y[self.r_flow + d * self.n_nodes : self.r_flow + (d + 1) * self.n_nodes]
        rc = self.cost(np.arange(len(p))) - pi[tg].sum(axis=1)
        rc -= np.where(p.start != p.end, mu[p.start] - mu[p.end], 0.0)
        rc += y[self.r_used + d]
        rc -= (p.time[d] + g.refill) * y[self.r_span + d]
        ready = self.ready_row(d)
        if ready is not None:
            rc -= (p.time[d] + g.refill) * y[ready]
        if self.balance is not None:
            rc += p.dist * y[self.r_len + d]
        for k, (a, b, _) in enumerate(self.cuts):
            if abs(y[self.r_cuts + k]) > 1e-12:
                rc -= np.where(self.touches(a, b), y[self.r_cuts + k], 0.0)
        return np.where(self.usable[d], rc, np.inf)
