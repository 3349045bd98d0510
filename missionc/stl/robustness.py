"""Exact (space) robustness of an STL spec on sampled signals.

Input: a `Spec` and `Signals`. Output: a `SpecResult` with the overall robustness of φ at
t = 0 (min over clauses) and per clause its value, the time and the drone of the sample that
decides it (the critical sample, found by following the argmin/argmax down the formula).

Semantics on samples t_k = k·T_s (docs/stl.md): min for ∧/always, max for ∨/eventually,
negation for ¬; a window [a, b] covers the sample offsets `sample_span(a, b, T_s)`, cut at
the last sample (an empty window gives always = +inf, eventually = −inf; the checker rejects
formulas whose windows at t = 0 reach past the horizon). Discrete predicates are Boolean:
+inf when they hold, −inf when they do not.

Evaluation is sparse and vectorised: a node is evaluated only at the sample indices its parent
needs; ∧ evaluates its cheap (discrete) children first and the others only where the running
min is not already −inf (∨ symmetric), which prunes the tr clauses to the few windows that end
with an installation. Windows use van Herk / Gil-Werman minima or a gather, never a Python
loop over windows. Results are identical to the recursive definition.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.ir.stl import (
    Always,
    And,
    BooleanPredicate,
    Clause,
    Eventually,
    InBox,
    Not,
    Or,
    OutBox,
    SpatialPredicate,
    Spec,
    StlFormula,
    Until,
)
from missionc.ir.verdict import ClauseResult
from missionc.stl.predicates import Sampler, drone_of
from missionc.stl.signals import Signals
from missionc.stl.sliding import sliding_max, sliding_min, until_unbounded
from missionc.vehicle.clock import sample_span

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_GATHER_LIMIT = 4_000_000

Trace = tuple[float, int, str | None, str | None]
"""(value, critical sample, drone, region) of a formula's decisive predicate."""


@dataclass(frozen=True, slots=True)
class SpecResult:
    """Robustness of φ (min over clauses) and of each clause; `worst` names the minimum."""

    robustness: float
    clauses: tuple[ClauseResult, ...]
    worst: str | None

    def clause(self, name: str) -> ClauseResult:
        return next(c for c in self.clauses if c.name == name)


class Evaluator(Sampler):
    """Exact robustness of formulas on one `Signals`, at arbitrary sample indices.

    `at(f, idx)` → values at the sorted unique indices `idx`; `trace(f, k)` → (value, critical
    sample, drone). Dense results of discrete subformulas are cached by value."""

    def __init__(self, signals: Signals) -> None:
        super().__init__(signals)
        self._dense: dict[StlFormula, FloatArray] = {}
        self._alive: dict[tuple[StlFormula, float], tuple[FloatArray, IntArray]] = {}
        # keyed by node identity; the node is kept alive in the value so its id stays unique
        self._discrete: dict[int, tuple[StlFormula, bool]] = {}

    # ------------------------------------------------------------------ helpers
    def is_discrete(self, f: StlFormula) -> bool:
        """Whether f reads only discrete data (cached by node identity)."""
        cached = self._discrete.get(id(f))
        if cached is not None:
            return cached[1]
        hit: bool
        if isinstance(f, BooleanPredicate):
            hit = True
        elif isinstance(f, SpatialPredicate):
            hit = False
        elif isinstance(f, Not | Always | Eventually):
            hit = self.is_discrete(f.child)
        elif isinstance(f, And | Or):
            hit = all([self.is_discrete(c) for c in f.children])
        else:
            hit = self.is_discrete(f.left) and self.is_discrete(f.right)
        self._discrete[id(f)] = (f, hit)
        return hit

    # ------------------------------------------------------------------ evaluation
    def at(self, f: StlFormula, idx: IntArray) -> FloatArray:
        """Robustness of f at the sorted unique sample indices idx (may be a read-only view)."""
        if idx.shape[0] == 0:
            return np.empty(0)
        if self.is_discrete(f) and not isinstance(f, BooleanPredicate):
            dense = self._dense.get(f)
            if dense is None:
                dense = self._compute(f, self.full())
                dense.flags.writeable = False  # cached: callers get read-only views
                self._dense[f] = dense
            return self.take(dense, idx)
        return self._compute(f, idx)

    def _dense_alive(self, f: StlFormula, dead: float) -> tuple[FloatArray, IntArray]:
        """Dense values of a discrete formula and the samples where they are not `dead`."""
        key = (f, dead)
        hit = self._alive.get(key)
        if hit is None:
            dense = self.at(f, self.full())
            hit = (dense, np.flatnonzero(dense != dead))
            self._alive[key] = hit
        return hit

    def _compute(self, f: StlFormula, idx: IntArray) -> FloatArray:
        if isinstance(f, Not):
            return -self.at(f.child, idx)
        if isinstance(f, And | Or):
            return self._junction(f, idx)
        if isinstance(f, Always | Eventually):
            ia, ib = sample_span(f.interval.lo, f.interval.hi, self.ts)
            return self.window(f.child, idx, ia, ib, isinstance(f, Always))
        if isinstance(f, Until):
            return self._until(f, idx)
        return self.predicate(f, idx)

    def _cost(self, f: StlFormula) -> int:
        if self.is_discrete(f):
            return 0
        if isinstance(f, SpatialPredicate):
            return 1
        return 2

    def _junction(self, f: And | Or, idx: IntArray) -> FloatArray:
        dead = -np.inf if isinstance(f, And) else np.inf
        pos, vals = self._sparse_junction(f, idx)
        if pos.shape[0] == idx.shape[0]:
            return vals
        out = np.full(idx.shape[0], dead)
        out[pos] = vals
        return out

    def _sparse_junction(self, f: And | Or, idx: IntArray) -> tuple[IntArray, FloatArray]:
        """(positions into idx still undecided, their values): every other entry of the
        junction is its absorbing value (−inf for ∧, +inf for ∨).

        Children are evaluated cheapest first (discrete ones from cached samples), each only at
        the undecided positions; a child junction of the other kind is merged sparsely (its
        absorbing value is this junction's neutral one)."""
        is_and = isinstance(f, And)
        dead = -np.inf if is_and else np.inf
        neutral = -dead
        comb = np.minimum if is_and else np.maximum
        n = idx.shape[0]
        contiguous = n > 0 and int(idx[-1]) - int(idx[0]) + 1 == n
        pos: IntArray | None = None  # None: every position is still undecided
        vals: FloatArray | None = None
        for c in sorted(f.children, key=self._cost):
            if pos is None:
                if vals is None and contiguous and self.is_discrete(c):
                    dense, alive = self._dense_alive(c, dead)
                    s0 = int(idx[0])
                    lo = int(np.searchsorted(alive, s0, side="left"))
                    hi = int(np.searchsorted(alive, s0 + n - 1, side="right"))
                    pos = alive[lo:hi] - s0
                    vals = dense[alive[lo:hi]]
                    continue
                if isinstance(c, And | Or) and isinstance(c, And) != is_and:
                    cpos, cvals = self._sparse_junction(c, idx)
                    if vals is None:
                        vals = np.full(n, neutral)
                    merged = comb(vals[cpos], cvals)
                    vals[cpos] = merged
                    if not (merged == dead).any():
                        continue
                else:
                    v = self.at(c, idx)
                    vals = v.copy() if vals is None else comb(vals, v)
                decided = vals == dead
                if decided.any():
                    pos = np.flatnonzero(~decided)
                    vals = vals[pos]
            else:
                assert vals is not None
                if pos.shape[0] == 0:
                    break
                vals = comb(vals, self.at(c, idx[pos]))
                keep = vals != dead
                if not keep.all():
                    pos, vals = pos[keep], vals[keep]
        assert vals is not None
        if pos is None:
            pos = np.arange(n, dtype=np.int64)
        return pos, vals

    def window(
        self, child: StlFormula, idx: IntArray, ia: int, ib: int, is_min: bool
    ) -> FloatArray:
        """min (or max) of child over samples [k + ia, min(k + ib, K − 1)] for k in idx."""
        neutral = np.inf if is_min else -np.inf
        out = np.full(idx.shape[0], neutral)
        if ia > ib:
            return out
        valid = np.flatnonzero(idx + ia <= self.k - 1)
        if valid.shape[0] == 0:
            return out
        ks = idx[valid]
        w = ib - ia + 1
        lo_r = int(ks[0]) + ia
        hi_r = min(int(ks[-1]) + ib, self.k - 1)
        span = hi_r - lo_r + 1
        if ks.shape[0] * w <= min(_GATHER_LIMIT, 2 * span):
            offs = ks[:, None] + np.arange(ia, ib + 1)[None, :]
            ok = offs <= self.k - 1
            inside = offs[ok]
            if ks.shape[0] < 2 or int(np.min(np.diff(ks))) >= w:
                need = inside  # disjoint windows: already sorted and unique
                where = np.arange(inside.shape[0])
            else:
                srt = np.sort(inside)
                need = srt[np.concatenate(([True], srt[1:] != srt[:-1]))]
                where = np.searchsorted(need, inside)
            vals = self.at(child, need)
            mat = np.full(offs.shape, neutral)
            mat[ok] = vals[where]
            out[valid] = mat.min(axis=1) if is_min else mat.max(axis=1)
            return out
        vals = self.at(child, np.arange(lo_r, hi_r + 1, dtype=np.int64))
        # pad so that every k in [ks[0], ks[-1]] has a full window
        total = int(ks[-1]) - int(ks[0]) + w
        padded = np.full(total, neutral)
        padded[:span] = vals
        red = sliding_min(padded, w) if is_min else sliding_max(padded, w)
        out[valid] = red[ks - ks[0]]
        return out

    def _until(self, f: Until, idx: IntArray) -> FloatArray:
        ia, ib = sample_span(f.interval.lo, f.interval.hi, self.ts)
        out = np.full(idx.shape[0], -np.inf)
        if ia > ib:
            return out
        first = self.window(f.left, idx, 0, ia - 1, True)
        some = self.window(f.right, idx, ia, ib, False)
        valid = np.flatnonzero(idx + ia <= self.k - 1)
        if valid.shape[0] == 0:
            return out
        start = int(idx[valid[0]]) + ia
        rng = np.arange(start, self.k, dtype=np.int64)
        u = until_unbounded(self.at(f.left, rng), self.at(f.right, rng))
        later = np.full(idx.shape[0], -np.inf)
        later[valid] = u[idx[valid] + ia - start]
        res: FloatArray = np.minimum(np.minimum(first, some), later)
        return res

    # ------------------------------------------------------------------ critical samples
    def trace(self, f: StlFormula, k: int) -> Trace:
        """(robustness at k, the sample that decides it, the drone and the region of its
        predicate)."""
        if isinstance(f, Not):
            v, kk, d, r = self.trace(f.child, k)
            return -v, kk, d, r
        if isinstance(f, And | Or):
            # values at k (short-circuit makes most children cheap), then follow the decisive one
            at_k = np.array([k], dtype=np.int64)
            here = [float(self.at(c, at_k)[0]) for c in f.children]
            i = int(np.argmin(here) if isinstance(f, And) else np.argmax(here))
            return self.trace(f.children[i], k)
        if isinstance(f, Always | Eventually):
            ia, ib = sample_span(f.interval.lo, f.interval.hi, self.ts)
            is_min = isinstance(f, Always)
            hi = min(k + ib, self.k - 1)
            if k + ia > hi:
                return (np.inf if is_min else -np.inf), k, None, None
            rng = np.arange(k + ia, hi + 1, dtype=np.int64)
            vals = self.at(f.child, rng)
            j = int(np.argmin(vals) if is_min else np.argmax(vals))
            return self.trace(f.child, int(rng[j]))
        if isinstance(f, Until):
            return self._trace_until(f, k)
        value = float(self.predicate(f, np.array([k], dtype=np.int64))[0])
        region = f.region if isinstance(f, InBox | OutBox) else None
        return value, k, drone_of(f), region

    def _trace_until(self, f: Until, k: int) -> Trace:
        ia, ib = sample_span(f.interval.lo, f.interval.hi, self.ts)
        hi = min(k + ib, self.k - 1)
        if ia > ib or k + ia > hi:
            return -np.inf, k, None, None
        rng = np.arange(k, hi + 1, dtype=np.int64)
        phi = self.at(f.left, rng)
        psi = self.at(f.right, rng)
        pre = np.concatenate(([np.inf], np.minimum.accumulate(phi)))[:-1]  # min phi[k..j-1]
        cand = np.minimum(psi, pre)[ia:]
        j = int(np.argmax(cand)) + ia
        if psi[j] <= pre[j]:
            return self.trace(f.right, k + j)
        i = int(np.argmin(phi[:j]))
        return self.trace(f.left, k + i)


def evaluate_clause(clause: Clause, ev: Evaluator) -> ClauseResult:
    """Robustness of one clause at t = 0 with its critical time, drone and region."""
    value, k, drone, region = ev.trace(clause.formula, 0)
    t = float(ev.s.times[min(k, ev.k - 1)])
    return ClauseResult(clause.name, float(value), t, drone if drone else clause.drone, region)


def evaluate(spec: Spec, signals: Signals) -> SpecResult:
    """Exact robustness of every clause and of φ (their min) at t = 0."""
    ev = Evaluator(signals)
    results = tuple(evaluate_clause(c, ev) for c in spec.clauses)
    if not results:
        return SpecResult(float("inf"), (), None)
    worst = min(results, key=lambda r: r.robustness)
    return SpecResult(worst.robustness, results, worst.name)


def robustness(f: StlFormula, signals: Signals, k: int = 0) -> float:
    """Exact robustness of one formula at sample k."""
    return float(Evaluator(signals).at(f, np.array([k], dtype=np.int64))[0])
