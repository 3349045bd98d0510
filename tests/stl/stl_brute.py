"""Brute-force recursive robustness (the definition, one sample at a time) and random specs."""

from __future__ import annotations

import math
import random

import numpy as np

from missionc.ir.formula import ArithOp, CmpOp, SignalKind
from missionc.ir.mission import Box
from missionc.ir.stl import (
    Always,
    And,
    Bin,
    Compare,
    Const,
    Distance,
    Eventually,
    InBox,
    Interval,
    Not,
    Num,
    Or,
    OutBox,
    PayloadCmp,
    PlanEvent,
    PlanEventKind,
    SExpr,
    Sig,
    StlFormula,
    Until,
)
from missionc.stl.signals import Signals

INF = math.inf


def bounds(itv: Interval, ts: float) -> tuple[int, int]:
    return math.ceil(itv.lo / ts - 1e-9), math.floor(itv.hi / ts + 1e-9)


def expr(e: SExpr, s: Signals, k: int) -> float:
    if isinstance(e, Num):
        return e.value
    if isinstance(e, Sig):
        if e.kind is SignalKind.DIST:
            a, b = s.positions[e.drones[0]][k], s.positions[e.drones[1]][k]
            return float(math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3))))
        name = e.kind.value
        if name in "xyz":
            return float(s.positions[e.drones[0]][k]["xyz".index(name)])
        v = s.velocities[e.drones[0]][k]
        if e.kind is SignalKind.SPEED:
            return float(math.sqrt(sum(float(c) ** 2 for c in v)))
        return float(v["xyz".index(name[1])])
    a, b = expr(e.left, s, k), expr(e.right, s, k)
    return a + b if e.op is ArithOp.ADD else a - b if e.op is ArithOp.SUB else a * b


def cmp(op: CmpOp, a: float, b: float) -> bool:
    return {CmpOp.LT: a < b, CmpOp.LE: a <= b, CmpOp.GT: a > b, CmpOp.GE: a >= b}[op]


def rho(f: StlFormula, s: Signals, k: int) -> float:
    """Robustness of f at sample k, straight from the definition in docs/stl.md."""
    n = s.n_samples
    ts = s.sample_period
    if isinstance(f, InBox | OutBox):
        p = s.positions[f.drone][k]
        m = min(min(p[i] - f.box.lo[i], f.box.hi[i] - p[i]) for i in range(3))
        return float(m if isinstance(f, InBox) else -m)
    if isinstance(f, Distance):
        a, b = s.positions[f.drone][k], s.positions[f.other][k]
        return float(math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3)))) - f.radius
    if isinstance(f, Compare):
        d = expr(f.left, s, k) - expr(f.right, s, k)
        return d if f.op in (CmpOp.GT, CmpOp.GE) else -d
    if isinstance(f, Const):
        return INF if f.value else -INF
    if isinstance(f, PayloadCmp):
        return INF if cmp(f.op, float(s.payload[f.drone][k]), f.value) else -INF
    if isinstance(f, PlanEvent):
        pay = s.payload[f.drone]
        if f.kind is PlanEventKind.DONE:
            return INF if s.times[k] >= s.finish.get(f.drone, 0.0) - 1e-9 else -INF
        if k + 1 >= n:
            return -INF
        if f.kind is PlanEventKind.INSTALL:
            return INF if pay[k + 1] == pay[k] - 1 else -INF
        return INF if pay[k + 1] > pay[k] else -INF
    if isinstance(f, Not):
        return -rho(f.child, s, k)
    if isinstance(f, And):
        return min(rho(c, s, k) for c in f.children)
    if isinstance(f, Or):
        return max(rho(c, s, k) for c in f.children)
    if isinstance(f, Always | Eventually):
        ia, ib = bounds(f.interval, ts)
        vals = [rho(f.child, s, j) for j in range(k + ia, min(k + ib, n - 1) + 1)]
        if isinstance(f, Always):
            return min(vals, default=INF)
        return max(vals, default=-INF)
    assert isinstance(f, Until)
    ia, ib = bounds(f.interval, ts)
    best = -INF
    for j in range(k + ia, min(k + ib, n - 1) + 1):
        left = min((rho(f.left, s, i) for i in range(k, j)), default=INF)
        best = max(best, min(rho(f.right, s, j), left))
    return best


# ---------------------------------------------------------------------------- random data

DRONES = ("d1", "d2")


def random_signals(rng: np.random.Generator, n: int, ts: float = 0.5) -> Signals:
    times = np.arange(n) * ts
    pos = {d: np.cumsum(rng.normal(0, 0.6, (n, 3)), axis=0) for d in DRONES}
    vel = {d: rng.normal(0, 1, (n, 3)) for d in DRONES}
    pay = {d: (3 - np.cumsum(rng.random(n) < 0.15)).astype(float) % 4 for d in DRONES}
    fin = {d: float(rng.integers(0, n)) * ts for d in DRONES}
    return Signals(times, pos, vel, pay, fin)


def random_formula(r: random.Random, depth: int, ts: float = 0.5) -> StlFormula:
    """A random formula with intervals on or between samples."""

    def itv() -> Interval:
        a = r.choice([0.0, 0.0, ts, 2 * ts, 0.3])
        return Interval(a, a + r.choice([0.0, ts, 2 * ts, 3.2 * ts, 6 * ts]))

    def leaf() -> StlFormula:
        d = r.choice(DRONES)
        box = Box((-1.0, -1.0, -1.0), (1.5, 2.0, 1.0))
        kind = r.randrange(7)
        if kind == 0:
            return InBox(d, box, "b")
        if kind == 1:
            return OutBox(d, box, "b")
        if kind == 2:
            return Distance("d1", "d2", 1.0)
        if kind == 3:
            sig = Sig(r.choice([SignalKind.X, SignalKind.VZ, SignalKind.SPEED]), (d,))
            rhs = Bin(ArithOp.MUL, Num(0.5), Sig(SignalKind.Y, (d,)))
            return Compare(r.choice(list(CmpOp)), Bin(ArithOp.ADD, sig, Num(0.3)), rhs)
        if kind == 4:
            return PayloadCmp(d, r.choice(list(CmpOp)), float(r.randrange(3)))
        if kind == 5:
            return PlanEvent(d, r.choice(list(PlanEventKind)))
        return Const(r.random() < 0.5)

    if depth == 0 or r.random() < 0.2:
        return leaf()
    op = r.randrange(7)
    sub = lambda: random_formula(r, depth - 1, ts)  # noqa: E731
    if op == 0:
        return Not(sub())
    if op == 1:
        return And(tuple(sub() for _ in range(r.randint(1, 3))))
    if op == 2:
        return Or(tuple(sub() for _ in range(r.randint(1, 3))))
    if op in (3, 4):
        return Always(itv(), sub())
    if op == 5:
        return Eventually(itv(), sub())
    return Until(itv(), sub(), sub())
