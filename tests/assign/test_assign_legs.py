"""Leg geometry: straight legs, detours over obstacle boxes, leg times in periods (a detour
timed as one move of its summed per-axis travel)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from missionc.assign.legs import Obstacles, leg_table, periods, segments_hit
from missionc.vehicle.legtime import axis_time, fastest_time, rest_time

FloatArray = NDArray[np.float64]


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
    # up 9.5 m to 10.5 while flying 3.5 m to the box, across its 3 m, down 9.5 m in 3.5 m
    assert math.isclose(tab.length[0, 0], 2 * math.hypot(3.5, 9.5) + 3.0, abs_tol=1e-4)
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


def _tower() -> tuple[Obstacles, FloatArray, FloatArray]:
    """A 30 m tower box between a low source and two destinations (one behind the tower, one
    beside the source, in the clear)."""
    obs = Obstacles.from_boxes([((48.0, -2.0, 0.0), (52.0, 2.0, 30.0))], top=80.0, margin=0.5)
    src = np.array([[0.0, 0.0, 5.0]])
    dst = np.array([[100.0, 0.0, 8.0], [0.0, 40.0, 5.0]])
    return obs, src, dst


def test_leg_over_a_tower_is_timed_by_its_summed_travel() -> None:
    """The climb, level flight and descent as one move with the axes together (the NLP blends
    the corners), shorter than the three pieces one after another from rest to rest."""
    obs, src, dst = _tower()
    v, a = np.array([8.0, 8.0, 3.0]), np.array([3.0, 3.0, 2.0])
    tab = leg_table(src, dst, obs)
    assert set(tab.detours) == {(0, 0)}
    cruise = 30.5 + 1e-6
    # climbing towards the tower, level over its 5 m (with the margin), descending past it
    pieces = ([47.5, 0.0, cruise - 5.0], [5.0, 0.0, 0.0], [47.5, 0.0, cruise - 8.0])
    together = float(rest_time(np.array([100.0, 0.0, 2 * cruise - 13.0]), v, a))
    t = tab.times(v, a, 0.5)
    assert t[0, 0] == int(periods(together, 0.5))
    one_by_one = sum(float(rest_time(np.array(d), v, a)) for d in pieces)
    assert together < one_by_one
    # the straight leg is the straight rest-to-rest estimate, as before
    assert t[0, 1] == int(periods(rest_time(dst[1] - src[0], v, a), 0.5))
    fast = tab.times(v, a, 0.5, fastest=True)
    quick = float(fastest_time(np.array([100.0, 0.0, 2 * cruise - 13.0]), v, a))
    assert fast[0, 0] == int(periods(quick, 0.5))


def test_take_off_climb_and_landing_flare_come_off_the_detour_ends() -> None:
    obs, src, dst = _tower()
    v, a = np.array([8.0, 8.0, 3.0]), np.array([3.0, 3.0, 2.0])
    tab = leg_table(src, dst, obs)
    cruise = 30.5 + 1e-6
    secs = tab.times(v, a, 0.01, rise=4.0, drop=2.0, fastest=True)[0, 0] * 0.01
    expect = float(fastest_time(np.array([100.0, 0.0, (cruise - 9.0) + (cruise - 10.0)]), v, a))
    assert math.isclose(secs, expect, abs_tol=0.01)
    # a climb above the cruise height: level at the climb's top, then the whole descent
    high = tab.times(v, a, 0.01, rise=40.0, fastest=True)[0, 0] * 0.01
    expect = float(fastest_time(np.array([100.0, 0.0, 45.0 - 8.0]), v, a))
    assert math.isclose(high, expect, abs_tol=0.01)
