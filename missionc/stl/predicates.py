"""Sample-level values of the STL predicates and signal expressions (exact semantics).

Input: `Signals` and sorted unique sample indices. Output: margins in metres for spatial
predicates (boxes, boxes turned in space by `missionc.ir.solid`, distances, comparisons),
±inf for discrete ones (payload comparisons and plan events read from the payload signal).
`Sampler` is the base of the exact evaluator.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc.ir.formula import ArithOp, CmpOp, SignalKind
from missionc.ir.solid import OrientedBox, outside_margin
from missionc.ir.stl import (
    Bin,
    Compare,
    Const,
    Distance,
    InBox,
    Num,
    OutBox,
    PayloadCmp,
    PlanEvent,
    PlanEventKind,
    SExpr,
    Sig,
    StlFormula,
)
from missionc.stl.signals import Signals

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _cmp(op: CmpOp, a: FloatArray, b: float) -> NDArray[np.bool_]:
    if op is CmpOp.LT:
        return a < b
    if op is CmpOp.LE:
        return a <= b
    if op is CmpOp.GT:
        return a > b
    return a >= b


def _bool(mask: NDArray[np.bool_]) -> FloatArray:
    return np.where(mask, np.inf, -np.inf)


class Sampler:
    """Predicate values of one `Signals` at sample indices (position and event caches)."""

    def __init__(self, signals: Signals) -> None:
        self.s = signals
        self.k = signals.n_samples
        self.ts = signals.sample_period
        self._events: dict[PlanEvent, FloatArray] = {}
        self._pos_t: dict[str, FloatArray] = {}

    def take(self, arr: FloatArray, idx: IntArray) -> FloatArray:
        n = idx.shape[0]
        if n and int(idx[-1]) - int(idx[0]) + 1 == n:
            return arr[int(idx[0]) : int(idx[-1]) + 1]
        return arr[idx]

    def full(self) -> IntArray:
        return np.arange(self.k, dtype=np.int64)

    # ------------------------------------------------------------------ values
    def expr(self, e: SExpr, idx: IntArray) -> FloatArray:
        if isinstance(e, Num):
            return np.full(idx.shape[0], e.value)
        if isinstance(e, Sig):
            return self.signal(e, idx)
        a, b = self.expr(e.left, idx), self.expr(e.right, idx)
        if e.op is ArithOp.ADD:
            return a + b
        if e.op is ArithOp.SUB:
            return a - b
        return a * b

    def signal(self, sig: Sig, idx: IntArray) -> FloatArray:
        k = sig.kind
        if k is SignalKind.DIST:
            p = self.take(self.s.position(sig.drones[0]), idx)
            q = self.take(self.s.position(sig.drones[1]), idx)
            dist: FloatArray = np.sqrt(np.sum((p - q) ** 2, axis=1))
            return dist
        axis = {"x": 0, "y": 1, "z": 2, "vx": 0, "vy": 1, "vz": 2}
        if k in (SignalKind.X, SignalKind.Y, SignalKind.Z):
            return self.take(self.s.position(sig.drones[0]), idx)[:, axis[k.value]].copy()
        v = self.take(self.s.velocity(sig.drones[0]), idx)
        if k is SignalKind.SPEED:
            speed: FloatArray = np.sqrt(np.sum(v**2, axis=1))
            return speed
        return v[:, axis[k.value]].copy()

    def _axes(self, drone: str) -> FloatArray:
        """Positions of a drone as a contiguous [3, K] array (cached)."""
        hit = self._pos_t.get(drone)
        if hit is None:
            hit = np.ascontiguousarray(self.s.position(drone).T)
            hit.flags.writeable = False
            self._pos_t[drone] = hit
        return hit

    def box_margin(self, drone: str, lo: FloatArray, hi: FloatArray, idx: IntArray) -> FloatArray:
        axes = self._axes(drone)
        n = idx.shape[0]
        if n and int(idx[-1]) - int(idx[0]) + 1 == n:
            p = axes[:, int(idx[0]) : int(idx[-1]) + 1]
        else:
            p = axes[:, idx]
        out: FloatArray = np.minimum(p[0] - lo[0], hi[0] - p[0])
        for j in (1, 2):
            np.minimum(out, p[j] - lo[j], out=out)
            np.minimum(out, hi[j] - p[j], out=out)
        return out

    def solid_margin(self, drone: str, solid: OrientedBox, idx: IntArray) -> FloatArray:
        """Inside margin of a drone in a box turned in space: min of the face margins."""
        p = self.take(self.s.position(drone), idx)
        out: FloatArray = -outside_margin(solid, p)
        return out

    def predicate(self, f: StlFormula, idx: IntArray) -> FloatArray:
        if isinstance(f, InBox | OutBox):
            if f.solid is not None and not f.solid.aligned:
                m = self.solid_margin(f.drone, f.solid, idx)
            else:
                m = self.box_margin(f.drone, np.asarray(f.box.lo), np.asarray(f.box.hi), idx)
            return m if isinstance(f, InBox) else -m
        if isinstance(f, Distance):
            p = self.take(self.s.position(f.drone), idx)
            q = self.take(self.s.position(f.other), idx)
            out: FloatArray = np.sqrt(np.sum((p - q) ** 2, axis=1)) - f.radius
            return out
        if isinstance(f, Compare):
            diff = self.expr(f.left, idx) - self.expr(f.right, idx)
            return diff if f.op in (CmpOp.GT, CmpOp.GE) else -diff
        if isinstance(f, Const):
            return np.full(idx.shape[0], np.inf if f.value else -np.inf)
        if isinstance(f, PayloadCmp):
            return _bool(_cmp(f.op, self.take(self.s.payload_of(f.drone), idx), f.value))
        assert isinstance(f, PlanEvent)
        return self.take(self._event(f), idx)

    def _event(self, f: PlanEvent) -> FloatArray:
        hit = self._events.get(f)
        if hit is None:
            hit = self._event_dense(f)
            hit.flags.writeable = False  # cached: callers get read-only views
            self._events[f] = hit
        return hit

    def _event_dense(self, f: PlanEvent) -> FloatArray:
        if f.kind is PlanEventKind.DONE:
            t = self.s.times
            return _bool(t >= self.s.finish.get(f.drone, 0.0) - 1e-9 * max(1.0, float(t[-1])))
        pay = self.s.payload_of(f.drone)
        nxt = np.append(pay[1:], pay[-1])
        if f.kind is PlanEventKind.INSTALL:
            mask = nxt == pay - 1.0
        else:
            mask = nxt > pay
        mask[-1] = False
        return _bool(mask)


def drone_of(f: StlFormula) -> str | None:
    if isinstance(f, InBox | OutBox | Distance | PayloadCmp | PlanEvent):
        return f.drone
    if isinstance(f, Compare):
        for e in (f.left, f.right):
            d = _expr_drone(e)
            if d is not None:
                return d
    return None


def _expr_drone(e: SExpr) -> str | None:
    if isinstance(e, Sig):
        return e.drones[0]
    if isinstance(e, Bin):
        return _expr_drone(e.left) or _expr_drone(e.right)
    return None
