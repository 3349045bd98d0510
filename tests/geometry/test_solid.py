"""Oriented boxes: the margins every stage reads, against their definitions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from missionc.ir.mission import Box, Obstacle
from missionc.ir.solid import (
    OrientedBox,
    distance,
    face_margins,
    face_plane,
    local_points,
    outside_margin,
    solids_overlap,
)

RNG = np.random.default_rng(17)


def _turned(
    yaw: float, pitch: float, lo: tuple[float, float, float], hi: tuple[float, float, float]
) -> OrientedBox:
    e1 = (math.cos(yaw) * math.cos(pitch), math.sin(yaw) * math.cos(pitch), math.sin(pitch))
    e2 = (-math.sin(yaw), math.cos(yaw), 0.0)
    e3 = (
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    )
    return OrientedBox((e1, e2, e3), lo, hi)


def test_aligned_box_has_the_box_margins() -> None:
    box = Box((0.0, -1.0, 2.0), (3.0, 1.0, 4.0))
    solid = OrientedBox.axis_aligned(box.lo, box.hi)
    p = RNG.uniform(-5, 8, size=(200, 3))
    lo, hi = np.asarray(box.lo), np.asarray(box.hi)
    m = face_margins(solid, p)
    assert np.array_equal(m[:, 0::2], lo[None, :] - p)  # the same numbers, not just close
    assert np.array_equal(m[:, 1::2], p - hi[None, :])
    assert solid.bounds() == (box.lo, box.hi)
    assert Obstacle("o", box).solid == solid


def test_turned_box_margins_are_those_of_its_own_frame() -> None:
    solid = _turned(0.7, 0.1, (10.0, -0.5, 3.0), (14.0, 0.5, 3.6))
    p = RNG.uniform(-20, 20, size=(300, 3))
    q = local_points(solid, p)
    r = np.asarray(solid.axes)
    assert np.allclose(q, p @ r.T)
    inside = np.all((q >= solid.lo) & (q <= solid.hi), axis=1)
    assert np.array_equal(outside_margin(solid, p) <= 0, inside)
    # each face's plane gives its margin
    for f in range(6):
        n, b = face_plane(solid, f)
        assert np.allclose(p @ n - b, face_margins(solid, p)[:, f])
    # Euclidean distance: to the nearest point of the box, found by clamping in its frame
    clamp = np.clip(q, solid.lo, solid.hi)
    assert np.allclose(distance(solid, p), np.linalg.norm(q - clamp, axis=1))


def test_bounds_hold_the_corners_and_contains_agrees() -> None:
    solid = _turned(-2.1, -0.3, (-1.0, -2.0, 5.0), (3.0, 2.0, 6.0))
    lo, hi = solid.bounds()
    for c in solid.corners():
        assert all(lo[i] - 1e-12 <= c[i] <= hi[i] + 1e-12 for i in range(3))
        assert solid.contains(c) or outside_margin(solid, np.asarray([c]))[0] <= 1e-12
    centre = solid.center
    assert solid.contains(centre)


def test_axes_must_be_orthonormal() -> None:
    with pytest.raises(ValueError):
        OrientedBox(((1.0, 0.0, 0.0), (0.5, 1.0, 0.0), (0.0, 0.0, 1.0)), (0, 0, 0), (1, 1, 1))
    with pytest.raises(ValueError):
        Obstacle(
            "small",
            Box((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
            shape=_turned(0.5, 0.0, (0.0, 0.0, 0.0), (2.0, 1.0, 1.0)),
        )


@pytest.mark.parametrize("seed", range(6))
def test_overlap_agrees_with_sampling(seed: int) -> None:
    rng = np.random.default_rng(seed)
    a = _turned(rng.uniform(-3, 3), rng.uniform(-0.5, 0.5), (0.0, 0.0, 0.0), (2.0, 1.0, 1.0))
    for _ in range(20):
        c = rng.uniform(-2, 4, size=3)
        b = OrientedBox.axis_aligned(
            (c[0] - 0.5, c[1] - 0.5, c[2] - 0.4), (c[0] + 0.5, c[1] + 0.5, c[2] + 0.4)
        )
        # sample b's interior; a point strictly inside both proves an overlap
        pts = rng.uniform(np.asarray(b.lo), np.asarray(b.hi), size=(4000, 3))
        seen = bool((outside_margin(a, pts) < -1e-9).any())
        if seen:
            assert solids_overlap(a, b)
        if not solids_overlap(a, b):
            assert not seen
