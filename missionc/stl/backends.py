"""Array backends of the smooth robustness and the soft reductions written over them.

Values are column vectors (n × 1) and matrices (n × m). `NumpyBackend` works on numpy float
arrays, `CasadiBackend` on CasADi SX/MX/DM matrices with whole-vector ops (log-sum-exp is
written by hand, shifted by the exact row min/max: `casadi.logsumexp` has no SX form).
"""

from __future__ import annotations

import enum
import functools
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


class MaxKind(enum.Enum):
    """Soft-max variant: log-sum-exp (over-estimates) or weighted (under-estimates)."""

    LSE = "lse"
    WEIGHTED = "weighted"


class Backend(Protocol):
    """Array operations the smooth semantics needs (vectors are n × 1 matrices)."""

    def const(self, values: FloatArray) -> Any: ...
    def column(self, mat: Any, j: int, idx: IntArray) -> Any: ...
    def gather(self, vec: Any, idx: IntArray) -> Any: ...
    def gather2d(self, vec: Any, idx: IntArray) -> Any: ...
    def hstack(self, cols: list[Any]) -> Any: ...
    def row_min(self, m: Any) -> Any: ...
    def row_max(self, m: Any) -> Any: ...
    def row_sum(self, m: Any) -> Any: ...
    def sub_col(self, m: Any, col: Any) -> Any: ...
    def exp(self, x: Any) -> Any: ...
    def log(self, x: Any) -> Any: ...
    def sqrt(self, x: Any) -> Any: ...
    def n_cols(self, m: Any) -> int: ...
    def scalar(self, x: Any) -> Any: ...


class NumpyBackend:
    """Backend on numpy float arrays."""

    def const(self, values: FloatArray) -> Any:
        return np.asarray(values, dtype=np.float64).reshape(-1, 1)

    def column(self, mat: Any, j: int, idx: IntArray) -> Any:
        return np.asarray(mat, dtype=np.float64)[idx, j].reshape(-1, 1)

    def gather(self, vec: Any, idx: IntArray) -> Any:
        return vec[idx, :]

    def gather2d(self, vec: Any, idx: IntArray) -> Any:
        return vec[:, 0][idx]

    def hstack(self, cols: list[Any]) -> Any:
        return np.hstack(cols)

    def row_min(self, m: Any) -> Any:
        return m.min(axis=1, keepdims=True)

    def row_max(self, m: Any) -> Any:
        return m.max(axis=1, keepdims=True)

    def row_sum(self, m: Any) -> Any:
        return m.sum(axis=1, keepdims=True)

    def sub_col(self, m: Any, col: Any) -> Any:
        return m - col

    def exp(self, x: Any) -> Any:
        return np.exp(x)

    def log(self, x: Any) -> Any:
        return np.log(x)

    def sqrt(self, x: Any) -> Any:
        return np.sqrt(x)

    def n_cols(self, m: Any) -> int:
        return int(m.shape[1])

    def scalar(self, x: Any) -> Any:
        return float(np.asarray(x).reshape(-1)[0])


class CasadiBackend:
    """Backend on CasADi SX/MX/DM matrices (vectorised ops; log-sum-exp written by hand)."""

    def __init__(self) -> None:
        import casadi

        self.ca = casadi

    def const(self, values: FloatArray) -> Any:
        return self.ca.DM(np.asarray(values, dtype=np.float64).reshape(-1, 1))

    def column(self, mat: Any, j: int, idx: IntArray) -> Any:
        n = int(mat.shape[0])
        if idx.shape[0] == n and (n == 0 or (int(idx[0]) == 0 and int(idx[-1]) == n - 1)):
            return mat[:, j]
        return mat[idx.tolist(), j]

    def gather(self, vec: Any, idx: IntArray) -> Any:
        return vec[idx.tolist(), 0]

    def gather2d(self, vec: Any, idx: IntArray) -> Any:
        n, w = idx.shape
        flat = vec[idx.ravel(order="F").tolist(), 0]
        return self.ca.reshape(flat, n, w)

    def hstack(self, cols: list[Any]) -> Any:
        return self.ca.horzcat(*cols)

    def _reduce(self, m: Any, op: Any, whole: Any) -> Any:
        if int(m.shape[0]) == 1:
            return whole(m)
        cols = [m[:, j] for j in range(int(m.shape[1]))]
        return functools.reduce(op, cols)

    def row_min(self, m: Any) -> Any:
        return self._reduce(m, self.ca.fmin, self.ca.mmin)

    def row_max(self, m: Any) -> Any:
        return self._reduce(m, self.ca.fmax, self.ca.mmax)

    def row_sum(self, m: Any) -> Any:
        return self.ca.sum2(m)

    def sub_col(self, m: Any, col: Any) -> Any:
        return m - self.ca.repmat(col, 1, int(m.shape[1]))

    def exp(self, x: Any) -> Any:
        return self.ca.exp(x)

    def log(self, x: Any) -> Any:
        return self.ca.log(x)

    def sqrt(self, x: Any) -> Any:
        return self.ca.sqrt(x)

    def n_cols(self, m: Any) -> int:
        return int(m.shape[1])

    def scalar(self, x: Any) -> Any:
        return x[0, 0]


def soft_min_rows(b: Backend, m: Any, c: float) -> Any:
    """Row-wise soft-min (log-sum-exp, shifted by the row min): ≤ the row min."""
    if b.n_cols(m) == 1:
        return m
    s = b.row_min(m)
    return s - b.log(b.row_sum(b.exp(b.sub_col(m, s) * (-c)))) * (1.0 / c)


def soft_max_rows(b: Backend, m: Any, c: float, kind: MaxKind = MaxKind.LSE) -> Any:
    """Row-wise soft-max: log-sum-exp (≥ max) or Mehdipour–Vasile–Belta weighted (≤ max)."""
    if b.n_cols(m) == 1:
        return m
    s = b.row_max(m)
    e = b.exp(b.sub_col(m, s) * c)
    if kind is MaxKind.WEIGHTED:
        return b.row_sum(m * e) / b.row_sum(e)
    return s + b.log(b.row_sum(e)) * (1.0 / c)
