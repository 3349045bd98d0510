"""Vectorised sample-window kernels shared by the exact evaluator.

- `sliding_min/max(x, w)`: y[i] = min(x[i : i + w]) for i in 0 .. len(x) − w, by van Herk /
  Gil-Werman (block prefix and suffix minima, three passes, no loop over windows).
- `until_unbounded(phi, psi)`: U[k] = max_{j ≥ k} min(psi[j], min phi[k .. j−1]) on a finite
  signal, by a parallel (doubling) scan of the max-min recursion
  U[k] = max(psi[k], min(phi[k], U[k+1])), U[K] = −inf.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def sliding_min(x: FloatArray, w: int) -> FloatArray:
    """Window minima of width w ≥ 1 over x (len(x) ≥ w): result has len(x) − w + 1 entries."""
    n = x.shape[0]
    if w == 1:
        return x.copy()
    nb = -(-n // w)
    padded = np.full(nb * w, np.inf)
    padded[:n] = x
    blocks = padded.reshape(nb, w)
    prefix = np.minimum.accumulate(blocks, axis=1).ravel()
    suffix = np.minimum.accumulate(blocks[:, ::-1], axis=1)[:, ::-1].ravel()
    n_out = n - w + 1
    out: FloatArray = np.minimum(suffix[:n_out], prefix[w - 1 : w - 1 + n_out])
    return out


def sliding_max(x: FloatArray, w: int) -> FloatArray:
    """Window maxima of width w over x (see `sliding_min`)."""
    return -sliding_min(-x, w)


def until_unbounded(phi: FloatArray, psi: FloatArray) -> FloatArray:
    """U[k] = max over j ≥ k of min(psi[j], min(phi[k:j])) (empty min = +inf)."""
    # f_k(x) = max(a_k, min(b_k, x)); f∘g = (max(a1, min(b1, a2)), min(b1, b2)).
    a = psi.astype(np.float64, copy=True)
    b = phi.astype(np.float64, copy=True)
    n = a.shape[0]
    step = 1
    while step < n:
        a_next = a[step:]
        b_next = b[step:]
        new_a = np.maximum(a[:-step], np.minimum(b[:-step], a_next))
        new_b = np.minimum(b[:-step], b_next)
        a[:-step] = new_a
        b[:-step] = new_b
        step *= 2
    return a
