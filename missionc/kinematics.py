"""Leg-time estimate of the motion primitives (METHOD.md, from the authors' code).

Input: a displacement and per-axis velocity and acceleration limits. Output: the time a
straight rest-to-rest leg needs, per axis `max(15/8·|Δ|/v_max, sqrt(60c(2c²−3c+1)|Δ|/a_max))`
with c = (√3 − 1)/(2√3), the slowest axis deciding.
"""

from __future__ import annotations

import math

from missionc.ir.mission import Vec3

_C = (math.sqrt(3.0) - 1.0) / (2.0 * math.sqrt(3.0))
_ACCEL_FACTOR = 60.0 * _C * (2.0 * _C * _C - 3.0 * _C + 1.0)


def axis_time(distance: float, v_max: float, a_max: float) -> float:
    """Time for one axis to move `distance` under the velocity and acceleration limits."""
    d = abs(distance)
    return max(15.0 / 8.0 * d / v_max, math.sqrt(_ACCEL_FACTOR * d / a_max))


def leg_time(a: Vec3, b: Vec3, v_max: Vec3, a_max: Vec3) -> float:
    """Estimated time of the straight leg from `a` to `b` (seconds)."""
    return max(axis_time(b[i] - a[i], v_max[i], a_max[i]) for i in range(3))
