"""The fast exact evaluator equals the brute-force definition on random formulas and signals."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from stl_brute import random_formula, random_signals, rho

from missionc.stl.robustness import Evaluator
from missionc.stl.sliding import sliding_max, sliding_min, until_unbounded


def _close(a: float, b: float) -> bool:
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= 1e-9


@pytest.mark.parametrize("seed", range(60))
def test_random_formulas_match_bruteforce(seed: int) -> None:
    r = random.Random(seed)
    rng = np.random.default_rng(seed)
    sig = random_signals(rng, n=r.randint(1, 30))
    f = random_formula(r, depth=3)
    ev = Evaluator(sig)
    idx = np.arange(sig.n_samples, dtype=np.int64)
    fast = ev.at(f, idx)
    # sparse requests give the same values as the dense one
    sub = np.array(sorted(r.sample(range(sig.n_samples), k=max(1, sig.n_samples // 3))))
    sparse = Evaluator(sig).at(f, sub)
    for k in range(sig.n_samples):
        assert _close(float(fast[k]), rho(f, sig, k)), (seed, k, f)
    for i, k in enumerate(sub):
        assert _close(float(sparse[i]), float(fast[k]))
    value, kk, _, _ = Evaluator(sig).trace(f, 0)
    assert _close(value, float(fast[0]))
    assert 0 <= kk < sig.n_samples


@pytest.mark.parametrize("seed", range(20))
def test_sliding_windows_and_until_kernels(seed: int) -> None:
    rng = np.random.default_rng(seed)
    x = rng.normal(size=int(rng.integers(1, 60)))
    for w in range(1, x.shape[0] + 1):
        mins = sliding_min(x, w)
        maxs = sliding_max(x, w)
        for i in range(x.shape[0] - w + 1):
            assert mins[i] == x[i : i + w].min()
            assert maxs[i] == x[i : i + w].max()
    phi, psi = rng.normal(size=x.shape[0]), rng.normal(size=x.shape[0])
    u = until_unbounded(phi, psi)
    for k in range(x.shape[0]):
        want = max(min(psi[j], min(phi[k:j], default=math.inf)) for j in range(k, x.shape[0]))
        assert u[k] == want
