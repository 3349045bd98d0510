"""User requirements the epigraph NLP can carry as linear rows.

Input: the requirement clauses of the lowered specification (STL IR), the NLP layout. Output: rows
ρ ≤ margin at the NLP samples of the interval for every requirement of the form
`always[a, b] (c₁ ∧ c₂ ∧ …)` whose conjuncts are affine comparisons of x, y, z and constants,
or `in(d, box)`; each conjunct on the NLP's drones only is carried. The margin of an affine
function along the primitive deviates from the chord between NLP samples by at most
Σ|c_j|·a_max,j·h²/8, the tightening used. Other requirements are left to the verifier
(which checks every requirement).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.ir.formula import ArithOp, CmpOp, SignalKind
from missionc.ir.mission import Mission
from missionc.ir.stl import Always, And, Bin, Clause, Compare, InBox, Num, SExpr, Sig
from missionc.trajectory.layout import Layout, Rows
from missionc.vehicle.clock import sample_span

FloatArray = NDArray[np.float64]
_AXIS = {SignalKind.X: 0, SignalKind.Y: 1, SignalKind.Z: 2}


@dataclass(frozen=True, slots=True)
class Affine:
    """Σ coef[(drone, axis)]·p_axis(drone) + const."""

    coef: dict[tuple[str, int], float]
    const: float


def _affine(e: SExpr) -> Affine | None:
    if isinstance(e, Num):
        return Affine({}, e.value)
    if isinstance(e, Sig):
        axis = _AXIS.get(e.kind)
        return None if axis is None else Affine({(e.drones[0], axis): 1.0}, 0.0)
    if isinstance(e, Bin):
        a, b = _affine(e.left), _affine(e.right)
        if a is None or b is None:
            return None
        if e.op is ArithOp.MUL:
            if not a.coef:
                return Affine({k: a.const * v for k, v in b.coef.items()}, a.const * b.const)
            if not b.coef:
                return Affine({k: b.const * v for k, v in a.coef.items()}, a.const * b.const)
            return None
        sign = 1.0 if e.op is ArithOp.ADD else -1.0
        coef = dict(a.coef)
        for k, v in b.coef.items():
            coef[k] = coef.get(k, 0.0) + sign * v
        return Affine(coef, a.const + sign * b.const)
    return None


def _margins(f: object) -> list[Affine] | None:
    """Affine margins whose min is the robustness of the conjunction f, or None."""
    if isinstance(f, And):
        out: list[Affine] = []
        for c in f.children:
            m = _margins(c)
            if m is None:
                return None
            out += m
        return out
    if isinstance(f, Compare):
        a, b = _affine(f.left), _affine(f.right)
        if a is None or b is None:
            return None
        hi, lo = (a, b) if f.op in (CmpOp.GT, CmpOp.GE) else (b, a)
        coef = dict(hi.coef)
        for k, v in lo.coef.items():
            coef[k] = coef.get(k, 0.0) - v
        return [Affine(coef, hi.const - lo.const)]
    if isinstance(f, InBox):
        solid = f.exact
        out = []
        for i, axis in enumerate(solid.axes):  # a_i·p − lo_i and hi_i − a_i·p
            up = {(f.drone, j): axis[j] for j in range(3) if axis[j] != 0.0}
            out.append(Affine(up, -solid.lo[i]))
            out.append(Affine({k: -v for k, v in up.items()}, solid.hi[i]))
        return out
    return None


def add_requirement_rows(
    requirements: tuple[Clause, ...], mission: Mission, lay: Layout, rows: Rows, nlp_stride: int
) -> list[str]:
    """Add the rows of every supported requirement clause (of the lowered specification)
    that involves only the NLP's drones; returns the names of the requirements carried."""
    carried = []
    per, T = lay.per, lay.period
    h = T / (per // nlp_stride)
    col = {d: g for g, d in enumerate(lay.drones)}
    for clause in requirements:
        f = clause.formula
        if not isinstance(f, Always):
            continue
        margins = _margins(f.child)
        if margins is None or not margins:
            continue
        # each conjunct is a lower bound of the conjunction: carry those of the NLP's drones
        margins = [m for m in margins if m.coef and {d for d, _ in m.coef} <= set(col)]
        if not margins:
            continue
        k0, k1 = sample_span(f.interval.lo, min(f.interval.hi, lay.n * T), T / per)
        idx = np.arange(k0 - k0 % nlp_stride, k1 + 1, nlp_stride)
        idx = idx[(idx >= 0) & (idx <= lay.n * per)]
        if idx.size == 0:
            continue
        label = f"requirement `{clause.name[4:-1]}`"
        for m in margins:
            cols_l, vals_l = [], []
            tight = 0.0
            for (d, j), c in sorted(m.coef.items()):
                if c == 0.0:
                    continue
                cs, vs = lay.sample_rows(col[d], idx, np.full(idx.size, j))
                cols_l.append(cs)
                vals_l.append(c * vs)
                tight += abs(c) * mission.drone(d).a_max[j] * h * h / 8.0
            if not cols_l:
                continue
            cols = np.concatenate([*cols_l, np.full((idx.size, 1), lay.rho)], axis=1)
            vals = np.concatenate([*vals_l, -np.ones((idx.size, 1))], axis=1)
            rows.add(cols, vals, tight - m.const, np.inf, label)  # Σ c·p − ρ ≥ t − const
        carried.append(clause.name)
    return carried
