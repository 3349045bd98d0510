"""Smooth robustness: the same STL semantics with soft min/max, generic over a backend.

Input: a Spec, per drone positions (and velocities) as numpy arrays or CasADi SX/MX matrices
[K, 3], fixed sample times, and the plan's discrete data (payload, final landing). Output: a
scalar (float for numpy, a CasADi expression for CasADi) approximating the exact robustness.

- soft-min(x) = m − (1/C) log Σ exp(−C (x_i − m)), m = min x (log-sum-exp, shifted; ≤ min).
- soft-max(x) = m + (1/C) log Σ exp(C (x_i − m)), m = max x (≥ max), or the weighted form of
  Mehdipour, Vasile and Belta: Σ x_i e^{C (x_i − m)} / Σ e^{C (x_i − m)} (≤ max).
- C = mission.smoothing.stl (10) everywhere except inside dis clauses (smoothing.separation,
  5); the conjunction of clause values uses the STL constant.
- Discrete predicates (payload, plan events) are data: evaluated exactly and replaced by
  ±BIG (1e6), which soft-min/max treat as neutral or absorbing up to e^{−C·1e6}.
- A one-element reduction is exact. The shift m is computed with exact min/max; the value is
  mathematically independent of it, so derivatives stay smooth.
- Outside a box (or a box turned in space, along its own axes) is the soft-max of the six
  outward face margins. With the weighted soft-max
  every operator under-estimates, so a formula without negated spatial parts has smooth
  robustness ≤ exact robustness.

The semantics is written once (`_Smooth`) over a `Backend` whose values are column vectors
(n × 1) and matrices (n × m): `NumpyBackend` and `CasadiBackend` implement the same ops.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from missionc.ir.formula import ArithOp, CmpOp, SignalKind
from missionc.ir.mission import Smoothing
from missionc.ir.stl import (
    Always,
    And,
    ClauseKind,
    Compare,
    Const,
    Distance,
    Eventually,
    InBox,
    Not,
    Num,
    Or,
    OutBox,
    SExpr,
    Sig,
    Spec,
    StlFormula,
    Until,
)
from missionc.stl.backends import (
    Backend,
    CasadiBackend,
    MaxKind,
    NumpyBackend,
    soft_max_rows,
    soft_min_rows,
)
from missionc.stl.robustness import Evaluator
from missionc.stl.signals import Signals
from missionc.vehicle.clock import sample_span

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

BIG = 1e6
"""Stand-in for ±inf (Boolean predicates, empty windows) in the smooth semantics."""

_UNTIL_LIMIT = 5_000_000


@dataclass(frozen=True, slots=True)
class SmoothOptions:
    """Smoothing constants and the soft-max variant."""

    c_stl: float = 10.0
    c_sep: float = 5.0
    max_kind: MaxKind = MaxKind.LSE

    @staticmethod
    def from_mission(s: Smoothing, max_kind: MaxKind = MaxKind.LSE) -> SmoothOptions:
        return SmoothOptions(s.stl, s.separation, max_kind)


def softmin(values: FloatArray, c: float) -> float:
    """Soft-min of a 1-D numpy array."""
    b = NumpyBackend()
    return float(soft_min_rows(b, np.asarray(values, dtype=np.float64).reshape(1, -1), c)[0, 0])


def softmax(values: FloatArray, c: float, kind: MaxKind = MaxKind.LSE) -> float:
    """Soft-max of a 1-D numpy array."""
    b = NumpyBackend()
    row = np.asarray(values, dtype=np.float64).reshape(1, -1)
    return float(soft_max_rows(b, row, c, kind)[0, 0])


# ------------------------------------------------------------------- the semantics


@dataclass(frozen=True, slots=True)
class SmoothData:
    """Signals for the smooth semantics: positions/velocities as backend matrices [K, 3];
    `discrete` carries times, payload and finish (numpy) for the Boolean predicates."""

    positions: Mapping[str, Any]
    velocities: Mapping[str, Any]
    discrete: Signals


class _Smooth:
    def __init__(self, b: Backend, data: SmoothData, opts: SmoothOptions) -> None:
        self.b = b
        self.data = data
        self.opts = opts
        self.k = data.discrete.n_samples
        self.ts = data.discrete.sample_period
        self.exact = Evaluator(data.discrete)
        self.c = opts.c_stl

    def smin(self, m: Any) -> Any:
        return soft_min_rows(self.b, m, self.c)

    def smax(self, m: Any) -> Any:
        return soft_max_rows(self.b, m, self.c, self.opts.max_kind)

    def pos(self, drone: str, j: int, idx: IntArray) -> Any:
        if drone not in self.data.positions:
            raise ValueError(f"no positions for drone `{drone}`")
        return self.b.column(self.data.positions[drone], j, idx)

    def vel(self, drone: str, j: int, idx: IntArray) -> Any:
        if drone not in self.data.velocities:
            raise ValueError(f"no velocities for drone `{drone}`")
        return self.b.column(self.data.velocities[drone], j, idx)

    def expr(self, e: SExpr, idx: IntArray) -> Any:
        if isinstance(e, Num):
            return self.b.const(np.full(idx.shape[0], e.value))
        if isinstance(e, Sig):
            d = e.drones[0]
            k = e.kind
            if k is SignalKind.DIST:
                sq = [(self.pos(d, j, idx) - self.pos(e.drones[1], j, idx)) for j in range(3)]
                return self.b.sqrt(sq[0] * sq[0] + sq[1] * sq[1] + sq[2] * sq[2])
            if k in (SignalKind.X, SignalKind.Y, SignalKind.Z):
                return self.pos(d, "xyz".index(k.value), idx)
            if k is SignalKind.SPEED:
                v = [self.vel(d, j, idx) for j in range(3)]
                return self.b.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            return self.vel(d, "xyz".index(k.value[1]), idx)
        a, c = self.expr(e.left, idx), self.expr(e.right, idx)
        if e.op is ArithOp.ADD:
            return a + c
        if e.op is ArithOp.SUB:
            return a - c
        return a * c

    def at(self, f: StlFormula, idx: IntArray) -> Any:
        """Smooth robustness of f at the sample indices idx, as an n × 1 backend vector."""
        if self.exact.is_discrete(f):
            vals = np.clip(self.exact.at(f, idx), -BIG, BIG)
            return self.b.const(vals)
        if isinstance(f, InBox | OutBox):
            faces = []
            pos = [self.pos(f.drone, j, idx) for j in range(3)]
            solid = f.solid if f.solid is not None and not f.solid.aligned else None
            for i in range(3):
                if solid is None:
                    p, lo, hi = pos[i], f.box.lo[i], f.box.hi[i]
                else:  # the coordinate along the solid's axis i
                    a = solid.axes[i]
                    p = pos[0] * a[0] + pos[1] * a[1] + pos[2] * a[2]
                    lo, hi = solid.lo[i], solid.hi[i]
                if isinstance(f, InBox):
                    faces += [p - lo, hi - p]
                else:
                    faces += [lo - p, p - hi]
            m = self.b.hstack(faces)
            # outside = OR of the six faces (for log-sum-exp this is −soft-min of the inside)
            return self.smin(m) if isinstance(f, InBox) else self.smax(m)
        if isinstance(f, Distance):
            d = [self.pos(f.drone, j, idx) - self.pos(f.other, j, idx) for j in range(3)]
            return self.b.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - f.radius
        if isinstance(f, Compare):
            diff = self.expr(f.left, idx) - self.expr(f.right, idx)
            return diff if f.op in (CmpOp.GT, CmpOp.GE) else -diff
        if isinstance(f, Const):  # pragma: no cover - discrete, handled above
            raise AssertionError
        if isinstance(f, Not):
            return -self.at(f.child, idx)
        if isinstance(f, And | Or):
            cols = [self.at(c, idx) for c in f.children]
            m = self.b.hstack(cols) if len(cols) > 1 else cols[0]
            return self.smin(m) if isinstance(f, And) else self.smax(m)
        if isinstance(f, Always | Eventually):
            ia, ib = sample_span(f.interval.lo, f.interval.hi, self.ts)
            m = self.window(f.child, idx, ia, ib, isinstance(f, Always))
            return self.smin(m) if isinstance(f, Always) else self.smax(m)
        assert isinstance(f, Until)
        return self.until(f, idx)

    def window(self, child: StlFormula, idx: IntArray, ia: int, ib: int, is_min: bool) -> Any:
        """n × W matrix of child values over each window (cut windows padded with ±BIG)."""
        pad = BIG if is_min else -BIG
        if ia > ib:
            return self.b.const(np.full(idx.shape[0], pad))
        offs = idx[:, None] + np.arange(ia, ib + 1)[None, :]
        ok = offs <= self.k - 1
        need = np.unique(offs[ok])
        if need.shape[0] == 0:
            return self.b.const(np.full(idx.shape[0], pad))
        vals = self.at(child, need)
        if bool(ok.all()):
            pos = np.searchsorted(need, offs)
            if idx.shape[0] == 1 and np.array_equal(pos[0], np.arange(need.shape[0])):
                return self._row(vals)
            return self.b.gather2d(vals, pos)
        # append one padding entry and point the cut offsets at it
        ext = self.b.hstack([self._row(vals), self._row(self.b.const(np.array([pad])))])
        pos = np.where(ok, np.searchsorted(need, np.minimum(offs, self.k - 1)), need.shape[0])
        return self.b.gather2d(self._col(ext), pos)

    def _row(self, vec: Any) -> Any:
        return vec.T

    def _col(self, row: Any) -> Any:
        return row.T

    def until(self, f: Until, idx: IntArray) -> Any:
        ia, ib = sample_span(f.interval.lo, f.interval.hi, self.ts)
        w = ib - ia + 1
        if ia > ib or idx.shape[0] * w * (ib + 1) > _UNTIL_LIMIT:
            if ia > ib:
                return self.b.const(np.full(idx.shape[0], -BIG))
            raise ValueError("until window too long for the smooth semantics")
        terms = []
        for j in range(ia, ib + 1):
            right = self.window(f.right, idx, j, j, False)
            if j == 0:
                terms.append(right)
                continue
            left = self.smin(self.window(f.left, idx, 0, j - 1, True))
            terms.append(self.smin(self.b.hstack([right, left])))
        return self.smax(self.b.hstack(terms) if len(terms) > 1 else terms[0])

    def clause_value(self, f: StlFormula, kind: ClauseKind) -> Any:
        self.c = self.opts.c_sep if kind is ClauseKind.DIS else self.opts.c_stl
        try:
            return self.at(f, np.zeros(1, dtype=np.int64))
        finally:
            self.c = self.opts.c_stl


def smooth_clauses(
    spec: Spec, data: SmoothData, backend: Backend, options: SmoothOptions
) -> list[tuple[str, Any]]:
    """(clause name, smooth robustness at t = 0 as a backend scalar) for every clause."""
    sem = _Smooth(backend, data, options)
    return [(c.name, backend.scalar(sem.clause_value(c.formula, c.kind))) for c in spec.clauses]


def smooth_spec(spec: Spec, data: SmoothData, backend: Backend, options: SmoothOptions) -> Any:
    """Smooth robustness of φ: soft-min (C_stl) of the clause values."""
    sem = _Smooth(backend, data, options)
    vals = [sem.clause_value(c.formula, c.kind) for c in spec.clauses]
    if not vals:
        return backend.scalar(backend.const(np.array([BIG])))
    return backend.scalar(soft_min_rows(backend, backend.hstack(vals), options.c_stl))


def smooth_robustness(
    spec: Spec,
    signals: Signals,
    backend: Backend | None = None,
    options: SmoothOptions | None = None,
) -> Any:
    """Smooth robustness of φ on numpy signals (backend numpy by default, or CasADi: then
    the numbers are DM constants and the result is a CasADi DM scalar)."""
    b = backend if backend is not None else NumpyBackend()
    opts = options if options is not None else SmoothOptions()
    if isinstance(b, CasadiBackend):
        pos = {d: b.ca.DM(p) for d, p in signals.positions.items()}
        vel = {d: b.ca.DM(v) for d, v in signals.velocities.items()}
    else:
        pos, vel = dict(signals.positions), dict(signals.velocities)
    return smooth_spec(spec, SmoothData(pos, vel, signals), b, opts)


def casadi_robustness(
    spec: Spec,
    positions: Mapping[str, Any],
    times: FloatArray,
    payload: Mapping[str, FloatArray] | None = None,
    finish: Mapping[str, float] | None = None,
    velocities: Mapping[str, Any] | None = None,
    options: SmoothOptions | None = None,
) -> Any:
    """CasADi scalar expression of the smooth robustness of φ.

    `positions` maps drone → K × 3 SX/MX (rows = samples at `times`); payload/finish are the
    plan's fixed data (needed only when the spec has discrete predicates, i.e. `lower`, not
    `lower_scheduled`); velocities (K × 3) only when a requirement reads vx/vy/vz/speed."""
    times = np.asarray(times, dtype=np.float64)
    k = times.shape[0]
    disc = Signals(
        times,
        {},
        {},
        {d: np.asarray(p, dtype=np.float64) for d, p in (payload or {}).items()},
        dict(finish or {}),
    )
    for d, p in positions.items():
        if tuple(p.shape) != (k, 3):
            raise ValueError(f"positions[{d}] has shape {p.shape}, expected ({k}, 3)")
    data = SmoothData(dict(positions), dict(velocities or {}), disc)
    return smooth_spec(spec, data, CasadiBackend(), options or SmoothOptions())


__all__ = [
    "BIG",
    "Backend",
    "CasadiBackend",
    "MaxKind",
    "NumpyBackend",
    "SmoothData",
    "SmoothOptions",
    "casadi_robustness",
    "smooth_clauses",
    "smooth_robustness",
    "smooth_spec",
    "soft_max_rows",
    "soft_min_rows",
    "softmax",
    "softmin",
]
