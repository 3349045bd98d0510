"""Leg times of the motion primitives (METHOD.md, from the authors' code).

Input: displacements and per-axis velocity and acceleration limits. Output: seconds.
- `axis_time`: the estimate of a straight rest-to-rest leg, per axis
  `max(15/8·|Δ|/v_max, sqrt(60c(2c²−3c+1)|Δ|/a_max))` with c = (√3 − 1)/(2√3), the slowest
  axis deciding (the peak velocity and acceleration of a smoothstep of that duration);
- `fastest_time`: the trapezoid at v_max with the primitives' largest acceleration, what the
  trajectory NLP can fly at best;
- `rest_time`: the rule a leg is timed by, the estimate but never below `fastest_time` (or
  `fastest_time` alone);
- `travel_time`: a polyline (a leg over the top of obstacles: climb, level flight, descent)
  timed as one straight move of its summed per-axis travel, `rest_time` of Σ|Δ| per axis.
  The trajectory NLP blends the corners (it climbs while it still flies towards the boxes and
  descends before it is past them), so it flies the whole leg at once; timing each piece
  from rest to rest only added makespan (+4 to +217 s on the geometry sweep) and lowered ρ.
The one copy: the assignment's leg table, the trajectory's guess, the replan's reach and the
checker's horizon bound (a lower bound: the straight leg's estimate) all read it.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Vec3

FloatArray = NDArray[np.float64]

_C = (math.sqrt(3.0) - 1.0) / (2.0 * math.sqrt(3.0))
_ACCEL_FACTOR = 60.0 * _C * (2.0 * _C * _C - 3.0 * _C + 1.0)

STEP_DV = 15.0 / 8.0 * math.sqrt(3.0) / 5.0
"""Largest velocity change per period of the trajectory's primitives, in units of a_max·T
(v_k = v_{k−1} + (15/8)·δ/T with |δ| ≤ a_max·T²·√3/5)."""


def axis_time(delta: FloatArray, v_max: FloatArray, a_max: FloatArray) -> FloatArray:
    """Seconds to move |delta| (…, 3) per axis, maximum over the axes (METHOD.md estimate):
    t = max(15/8 |Δ| / v_max, sqrt(60 c (2c² − 3c + 1) |Δ| / a_max))."""
    d = np.abs(delta)
    t = np.maximum(15.0 / 8.0 * d / v_max, np.sqrt(_ACCEL_FACTOR * d / a_max))
    return np.asarray(t.max(axis=-1), dtype=np.float64)


def fastest_time(delta: FloatArray, v_max: FloatArray, a_max: FloatArray) -> FloatArray:
    """Seconds to move |delta| (…, 3) per axis from rest to rest at best, maximum over the axes:
    the trapezoid profile at v_max with the primitives' largest acceleration
    `STEP_DV`·a_max (what the trajectory NLP can fly; `axis_time` is an estimate above it)."""
    d = np.abs(delta)
    acc = STEP_DV * a_max
    cruise = d >= v_max * v_max / acc
    with np.errstate(invalid="ignore"):
        t = np.where(cruise, d / v_max + v_max / acc, 2.0 * np.sqrt(d / acc))
    return np.asarray(t.max(axis=-1), dtype=np.float64)


def rest_time(
    delta: FloatArray, v_max: FloatArray, a_max: FloatArray, fastest: bool = False
) -> FloatArray:
    """Seconds of the straight rest-to-rest moves |delta| (…, 3): the `axis_time` estimate,
    never below `fastest_time` (the estimate's acceleration term is below what the primitives
    can fly on short legs at low acceleration limits); with `fastest`, `fastest_time`."""
    quick = fastest_time(delta, v_max, a_max)
    return quick if fastest else np.asarray(np.maximum(axis_time(delta, v_max, a_max), quick))


def travel_time(
    pieces: FloatArray, v_max: FloatArray, a_max: FloatArray, fastest: bool = False
) -> FloatArray:
    """Seconds of polylines flown as one move: `pieces` (…, k, 3) per-axis displacements →
    (…) `rest_time` of their summed per-axis travel Σ|Δ| (one piece: the straight leg's
    `rest_time`). Not the pieces one after another from rest to rest: the NLP blends the
    corners of a leg over the top, and this sum is the time it flies it in."""
    travel = np.abs(pieces).sum(axis=-2)
    return np.asarray(rest_time(travel, v_max, a_max, fastest), dtype=np.float64)


def leg_time(a: Vec3, b: Vec3, v_max: Vec3, a_max: Vec3) -> float:
    """Estimated time of the straight leg from `a` to `b` (seconds)."""
    delta = np.subtract(np.asarray(b, dtype=np.float64), np.asarray(a, dtype=np.float64))
    return float(axis_time(delta, np.asarray(v_max), np.asarray(a_max)))
