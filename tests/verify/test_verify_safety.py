"""Safety checks between samples: obstacle corners, closest approach, workspace."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from verify_cases import tiny_mission

from missionc.vehicle.separation import closest_approach
from missionc.verify.safety import check_safety, segment_box_entry


def _codes(diags: list) -> list[str]:  # type: ignore[type-arg]
    return [d.code for d in diags]


def test_corner_cut_between_samples_is_caught() -> None:
    m = tiny_mission()
    # both samples outside the block [4,6]x[-1,1]x[0,3]; the segment cuts its corner (4,-1)
    times = np.array([0.0, 1.0])
    p = np.array([[3.5, -0.3, 1.0], [4.5, -1.5, 1.0]])
    far = np.array([[-4.0, -7.0, 0.5], [-4.0, -7.0, 0.5]])
    diags = check_safety(m, times, {"d1": p, "d2": far})
    assert _codes(diags) == ["MC402"]
    assert "between samples" in diags[0].message and "`blk`" in diags[0].message
    # the samples alone are both outside the box
    lo, hi = np.array([4.0, -1.0, 0.0]), np.array([6.0, 1.0, 3.0])
    assert not np.any(np.all((p > lo) & (p < hi), axis=1))


def test_segment_past_the_corner_is_safe() -> None:
    m = tiny_mission()
    times = np.array([0.0, 1.0])
    p = np.array([[3.0, -0.5, 1.0], [4.5, -2.0, 1.0]])  # passes the corner at 0.35 m
    far = np.array([[-4.0, -7.0, 0.5], [-4.0, -7.0, 0.5]])
    assert check_safety(m, times, {"d1": p, "d2": far}) == []


def test_separation_between_samples() -> None:
    m = tiny_mission(separation=1.0)
    times = np.array([0.0, 1.0])
    # they swap places: 4 m apart at both samples, crossing mid-way at 0.2 m
    a = np.array([[-2.0, 0.1, 4.0], [2.0, 0.1, 4.0]])
    b = np.array([[2.0, -0.1, 4.0], [-2.0, -0.1, 4.0]])
    diags = check_safety(m, times, {"d1": a, "d2": b})
    assert _codes(diags) == ["MC405"]
    assert "0.200 m" in diags[0].message and "t = 0.50 s" in diags[0].message


def test_workspace() -> None:
    m = tiny_mission()
    times = np.array([0.0, 1.0, 2.0])
    a = np.array([[0.0, -4.0, 0.5], [0.0, -4.0, 7.0], [0.0, -4.0, 8.5]])
    b = a + np.array([3.0, 0.0, 0.0])
    assert _codes(check_safety(m, times, {"d1": a, "d2": b})) == ["MC406", "MC406"]


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-3, 3), min_size=6, max_size=6),
)
def test_slab_test_agrees_with_dense_sampling(xs: list[float]) -> None:
    a, b = np.array([xs[:3]]), np.array([xs[3:]])
    lo, hi = np.array([-1.0, -1.0, -1.0]), np.array([1.0, 0.5, 1.0])
    hit = bool(segment_box_entry(a, b, lo, hi).hit[0])
    tau = np.linspace(0, 1, 20001)[:, None]
    pts = a + tau * (b - a)
    depth = np.minimum(np.min(pts - lo, axis=1), np.min(hi - pts, axis=1))
    if depth.max() > 1e-3:
        assert hit
    if depth.max() < -1e-3:
        assert not hit


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=6, max_size=6))
def test_closest_approach_agrees_with_dense_sampling(xs: list[float]) -> None:
    r0, r1 = np.array([xs[:3]]), np.array([xs[3:]])
    dist, _ = closest_approach(r0, r1)
    tau = np.linspace(0, 1, 20001)[:, None]
    dense = np.min(np.linalg.norm(r0 + tau * (r1 - r0), axis=1))
    assert dist[0] <= dense + 1e-12 and dense - dist[0] < 1e-3
