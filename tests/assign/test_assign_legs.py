"""Leg geometry: straight legs, detours over obstacle boxes, leg times in periods."""

from __future__ import annotations

import math

import numpy as np

from missionc.assign.legs import Obstacles, leg_table, periods, segments_hit
from missionc.vehicle.legtime import axis_time


def test_slab_test_hits_and_misses() -> None:
    lo = np.array([[4.0, -1.0, 0.0]])
    hi = np.array([[6.0, 1.0, 10.0]])
    p = np.array([[0.0, 0.0, 5.0], [0.0, 0.0, 11.0], [0.0, 0.0, 5.0]])
    q = np.array([[10.0, 0.0, 5.0], [10.0, 0.0, 11.0], [3.0, 0.0, 5.0]])
    assert segments_hit(p, q, lo, hi)[:, 0].tolist() == [True, False, False]


def test_detour_goes_over_the_box_and_is_longer() -> None:
    obs = Obstacles.from_boxes([((4.0, -1.0, 0.0), (6.0, 1.0, 10.0))], top=50.0, margin=0.5)
    src = np.array([[0.0, 0.0, 1.0]])
    dst = np.array([[10.0, 0.0, 1.0], [0.0, 5.0, 1.0]])
    tab = leg_table(src, dst, obs)
    assert (0, 0) in tab.detours and (0, 1) not in tab.detours
    assert math.isclose(tab.length[0, 1], 5.0)
    # up 9.5 m to 10.5, across 10 m, down 9.5 m
    assert math.isclose(tab.length[0, 0], 9.5 + 10.0 + 9.5, abs_tol=1e-4)
    t = tab.times(np.array([2.0, 2.0, 1.0]), np.array([1.0, 1.0, 1.0]), 1.0)
    straight = periods(
        axis_time(np.array([10.0, 0.0, 0.0]), np.array([2.0, 2, 1]), np.array([1.0, 1, 1])), 1.0
    )
    assert t[0, 0] > straight


def test_leg_time_formula_and_rounding() -> None:
    v, a = np.array([3.0, 3.0, 2.0]), np.array([2.0, 2.0, 2.0])
    c = (math.sqrt(3) - 1) / (2 * math.sqrt(3))
    d = 10.0
    expect = max(15 / 8 * d / 3.0, math.sqrt(60 * c * (2 * c * c - 3 * c + 1) * d / 2.0))
    assert math.isclose(float(axis_time(np.array([d, 0.0, 0.0]), v, a)), expect)
    assert int(periods(expect, 1.0)) == math.ceil(expect)
    assert int(periods(3.0, 1.0)) == 3
