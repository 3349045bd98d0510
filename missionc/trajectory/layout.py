"""Variable layout of a trajectory NLP and sparse linear rows over it.

Input: the drones solved together, N periods, S dense samples per period. Output: column
indices of waypoint positions/velocities, the primitive's coefficients of a dense sample, and
`Rows`, a growing set of labelled linear constraints lb ≤ a·x ≤ ub stored as triplets.

Layout: drone g occupies columns [6g(N+1), 6(g+1)(N+1)): P[k, j] at base + 3k + j, then
V[k, j] at base + 3(N+1) + 3k + j; the robustness ρ is the last column.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from missionc.vehicle.primitives import shape_position

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True, slots=True)
class Layout:
    drones: tuple[str, ...]
    n: int
    per: int
    period: float

    @property
    def block(self) -> int:
        return 6 * (self.n + 1)

    @property
    def nx(self) -> int:
        return self.block * len(self.drones) + 1

    @property
    def rho(self) -> int:
        return self.nx - 1

    def pcol(self, g: int, k: IntArray | int, j: IntArray | int) -> IntArray:
        return np.asarray(g * self.block + 3 * np.asarray(k) + np.asarray(j), dtype=np.int64)

    def vcol(self, g: int, k: IntArray | int, j: IntArray | int) -> IntArray:
        return np.asarray(
            g * self.block + 3 * (self.n + 1) + 3 * np.asarray(k) + np.asarray(j), dtype=np.int64
        )

    def sample_coefficients(
        self, idx: IntArray
    ) -> tuple[IntArray, FloatArray, FloatArray, FloatArray]:
        """Dense sample i = k·S + s·S lies on segment k: p = a·P_k + b·P_{k+1} + c·V_k."""
        i = np.asarray(idx, dtype=np.int64)
        k = np.where(i > 0, (i - 1) // self.per, 0)
        s = (i - k * self.per) / self.per
        cs = shape_position(s.astype(np.float64))
        t = s * self.period
        return k, 1.0 - cs, cs, t - cs * self.period

    def sample_rows(self, g: int, idx: IntArray, axis: IntArray) -> tuple[IntArray, FloatArray]:
        """Columns [M, 3] and coefficients [M, 3] of sample positions p[idx, axis]."""
        k, a, b, c = self.sample_coefficients(idx)
        kk = np.minimum(k + 1, self.n)
        cols = np.stack([self.pcol(g, k, axis), self.pcol(g, kk, axis), self.vcol(g, k, axis)], 1)
        vals = np.stack([a, b, c], axis=1)
        return cols, vals

    def unpack(self, x: FloatArray, g: int) -> tuple[FloatArray, FloatArray]:
        """Positions and velocities [N+1, 3] of drone g from a solution vector."""
        base = g * self.block
        m = 3 * (self.n + 1)
        return x[base : base + m].reshape(-1, 3), x[base + m : base + 2 * m].reshape(-1, 3)

    def pack(self, x: FloatArray, g: int, p: FloatArray, v: FloatArray) -> None:
        base = g * self.block
        m = 3 * (self.n + 1)
        x[base : base + m] = p.ravel()
        x[base + m : base + 2 * m] = v.ravel()


@dataclass
class Rows:
    """Linear rows lb ≤ Σ vals·x[cols] ≤ ub; `label[r]` indexes `labels` (for diagnostics)."""

    cols: list[IntArray] = field(default_factory=list)
    vals: list[FloatArray] = field(default_factory=list)
    lb: list[FloatArray] = field(default_factory=list)
    ub: list[FloatArray] = field(default_factory=list)
    label: list[IntArray] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    count: int = 0
    rho_ub: float = np.inf
    """Upper bound on ρ from margins that are constants (samples of drones at their pads)."""

    def add(
        self,
        cols: IntArray,
        vals: FloatArray,
        lb: FloatArray | float,
        ub: FloatArray | float,
        label: str | IntArray,
    ) -> None:
        """Add M rows with columns and coefficients [M, n]; one label or label ids [M]."""
        m = cols.shape[0]
        if m == 0:
            return
        self.cols.append(np.asarray(cols, dtype=np.int64).reshape(m, -1))
        self.vals.append(np.asarray(vals, dtype=np.float64).reshape(m, -1))
        self.lb.append(np.broadcast_to(np.asarray(lb, dtype=np.float64), (m,)).copy())
        self.ub.append(np.broadcast_to(np.asarray(ub, dtype=np.float64), (m,)).copy())
        if isinstance(label, str):
            self.label.append(np.full(m, self.label_id(label), dtype=np.int64))
        else:
            self.label.append(np.asarray(label, dtype=np.int64))
        self.count += m

    def label_id(self, text: str) -> int:
        self.labels.append(text)
        return len(self.labels) - 1

    def triplets(self) -> tuple[IntArray, IntArray, FloatArray, FloatArray, FloatArray, IntArray]:
        """(row, col, val) with zeros dropped and duplicates summed, then lb, ub, label ids."""
        if not self.count:
            e = np.zeros(0)
            return e.astype(np.int64), e.astype(np.int64), e, e, e, e.astype(np.int64)
        rows_l, cols_l, vals_l = [], [], []
        r0 = 0
        for c, v in zip(self.cols, self.vals, strict=True):
            m, w = c.shape
            rows_l.append(np.repeat(np.arange(r0, r0 + m), w))
            cols_l.append(c.ravel())
            vals_l.append(v.ravel())
            r0 += m
        rows, cols, vals = np.concatenate(rows_l), np.concatenate(cols_l), np.concatenate(vals_l)
        keep = vals != 0.0
        rows, cols, vals = rows[keep], cols[keep], vals[keep]
        key = rows * (cols.max() + 1 if cols.size else 1) + cols
        uniq, inv = np.unique(key, return_inverse=True)
        summed = np.zeros(uniq.size)
        np.add.at(summed, inv, vals)
        first = np.zeros(uniq.size, dtype=np.int64)
        first[inv] = np.arange(inv.size)
        return (
            rows[first],
            cols[first],
            summed,
            np.concatenate(self.lb),
            np.concatenate(self.ub),
            np.concatenate(self.label),
        )
