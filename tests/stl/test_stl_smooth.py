"""Smooth robustness: bounds and convergence of the soft operators, numpy = CasADi."""

from __future__ import annotations

import random

import casadi as ca
import numpy as np
import pytest
import stl_cases as sc
from stl_brute import random_formula, random_signals

from missionc.ir.stl import Clause, ClauseKind, Spec
from missionc.stl.lower import lower, lower_scheduled
from missionc.stl.robustness import evaluate
from missionc.stl.signals import Signals
from missionc.stl.smooth_robustness import (
    BIG,
    CasadiBackend,
    MaxKind,
    NumpyBackend,
    SmoothData,
    SmoothOptions,
    casadi_robustness,
    smooth_clauses,
    smooth_robustness,
    softmax,
    softmin,
)


@pytest.mark.parametrize("seed", range(10))
def test_soft_operators_bound_and_converge(seed: int) -> None:
    x = np.random.default_rng(seed).normal(0, 3, size=int(5 + seed * 7))
    prev_gap = np.inf
    for c in (1.0, 5.0, 10.0, 100.0, 1000.0):
        lo = softmin(x, c)
        hi = softmax(x, c)
        w = softmax(x, c, MaxKind.WEIGHTED)
        assert lo <= x.min() + 1e-12
        assert hi >= x.max() - 1e-12
        assert w <= x.max() + 1e-12 and w >= x.min() - 1e-12
        gap = x.min() - lo
        assert gap <= prev_gap + 1e-12 and gap <= np.log(x.size) / c + 1e-12
        prev_gap = gap
    assert softmin(x, 1e4) == pytest.approx(x.min(), abs=1e-3)
    assert softmax(x, 1e4, MaxKind.WEIGHTED) == pytest.approx(x.max(), abs=1e-3)


def test_shift_keeps_large_values_finite() -> None:
    x = np.array([1e3, 1e3 + 1.0, -2e3])
    assert np.isfinite(softmin(x, 10.0)) and softmin(x, 10.0) == pytest.approx(-2e3)
    assert np.isfinite(softmax(x, 10.0)) and softmax(x, 10.0) == pytest.approx(1e3 + 1.0)


def _casadi_value(spec: Spec, sig: Signals, options: SmoothOptions) -> float:
    k = sig.n_samples
    pos = {d: ca.SX.sym(f"p_{d}", k, 3) for d in sig.positions}
    vel = {d: ca.SX.sym(f"v_{d}", k, 3) for d in sig.velocities}
    expr = casadi_robustness(spec, pos, sig.times, sig.payload, sig.finish, vel, options)
    fn = ca.Function("rho", [*pos.values(), *vel.values()], [expr])
    args = [sig.positions[d] for d in pos] + [sig.velocities[d] for d in vel]
    return float(fn(*args))


@pytest.mark.parametrize("seed", range(25))
def test_numpy_and_casadi_agree_on_random_formulas(seed: int) -> None:
    r = random.Random(seed)
    sig = random_signals(np.random.default_rng(seed), n=r.randint(1, 16))
    spec = Spec("m", 10.0, (Clause("a", random_formula(r, 3), ClauseKind.REQ),))
    for kind in MaxKind:
        opts = SmoothOptions(max_kind=kind)
        a = smooth_robustness(spec, sig, options=opts)
        b = _casadi_value(spec, sig, opts)
        assert a == pytest.approx(b, rel=1e-9, abs=1e-9)
        # the CasADi backend on numeric data gives the same number too
        c = float(smooth_robustness(spec, sig, CasadiBackend(), opts))
        assert a == pytest.approx(c, rel=1e-9, abs=1e-9)


def test_smooth_approaches_exact_on_the_mission() -> None:
    m = sc.mission()
    sig = sc.signals()
    for spec in (lower_scheduled(m, sc.plan()), lower(m)):
        exact = evaluate(spec, sig)
        data = SmoothData(sig.positions, sig.velocities, sig)
        for name, value in smooth_clauses(spec, data, NumpyBackend(), SmoothOptions(1e4, 1e4)):
            want = exact.clause(name).robustness
            if np.isinf(want):  # Boolean parts: ±inf exactly, ±BIG smoothly
                assert value == pytest.approx(np.sign(want) * BIG, rel=1e-6), name
            else:
                assert value == pytest.approx(want, abs=1e-2), name
        # with the weighted soft-max every operator under-estimates
        opts = SmoothOptions.from_mission(m.smoothing, MaxKind.WEIGHTED)
        low = smooth_robustness(spec, sig, options=opts)
        assert low <= exact.robustness + 1e-9
        for name, value in smooth_clauses(spec, data, NumpyBackend(), opts):
            assert value <= exact.clause(name).robustness + 1e-9, name


def test_casadi_expression_of_the_scheduled_spec() -> None:
    m, p = sc.mission(), sc.plan()
    sig = sc.signals()
    spec = lower_scheduled(m, p)
    opts = SmoothOptions.from_mission(m.smoothing)
    assert _casadi_value(spec, sig, opts) == pytest.approx(smooth_robustness(spec, sig, None, opts))
    # gradients exist and are finite at the data
    k = sig.n_samples
    pos = {d: ca.SX.sym(f"p_{d}", k, 3) for d in sig.positions}
    expr = casadi_robustness(spec, pos, sig.times, options=opts)
    flat = ca.vertcat(*[ca.vec(v) for v in pos.values()])
    grad = ca.Function("g", [flat], [ca.gradient(expr, flat)])
    g = np.array(grad(np.concatenate([sig.positions[d].ravel(order="F") for d in pos])))
    assert np.isfinite(g).all() and np.abs(g).sum() > 0


def _has_not(f: object) -> bool:
    from missionc.ir import stl

    if isinstance(f, stl.Not):
        return True
    kids: tuple[object, ...] = ()
    if isinstance(f, stl.And | stl.Or):
        kids = f.children
    elif isinstance(f, stl.Always | stl.Eventually):
        kids = (f.child,)
    elif isinstance(f, stl.Until):
        kids = (f.left, f.right)
    return any(_has_not(k) for k in kids)


@pytest.mark.parametrize("seed", range(40))
def test_weighted_smooth_under_estimates_without_negation(seed: int) -> None:
    r = random.Random(1000 + seed)
    f = random_formula(r, 3)
    while _has_not(f):
        f = random_formula(r, 3)
    sig = random_signals(np.random.default_rng(seed), n=r.randint(1, 20))
    spec = Spec("m", 10.0, (Clause("a", f, ClauseKind.REQ),))
    exact = float(np.clip(evaluate(spec, sig).robustness, -BIG, BIG))
    for c in (1.0, 10.0):
        opts = SmoothOptions(c, c, MaxKind.WEIGHTED)
        assert smooth_robustness(spec, sig, options=opts) <= exact + 1e-6
