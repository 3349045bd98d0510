"""Leg-time estimate of the motion primitives (METHOD.md, from the authors' code).

Input: displacements and per-axis velocity and acceleration limits. Output: the time a
straight rest-to-rest leg needs, per axis `max(15/8·|Δ|/v_max, sqrt(60c(2c²−3c+1)|Δ|/a_max))`
with c = (√3 − 1)/(2√3), the slowest axis deciding. The one copy of the estimate: the
assignment's leg table, the trajectory's guess and columns, the replan's reach and the
checker's horizon bound all read it.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Vec3

FloatArray = NDArray[np.float64]

_C = (math.sqrt(3.0) - 1.0) / (2.0 * math.sqrt(3.0))
_ACCEL_FACTOR = 60.0 * _C * (2.0 * _C * _C - 3.0 * _C + 1.0)


def axis_time(delta: FloatArray, v_max: FloatArray, a_max: FloatArray) -> FloatArray:
    """Seconds to move |delta| (…, 3) per axis, maximum over the axes (METHOD.md estimate):
    t = max(15/8 |Δ| / v_max, sqrt(60 c (2c² − 3c + 1) |Δ| / a_max))."""
    d = np.abs(delta)
    t = np.maximum(15.0 / 8.0 * d / v_max, np.sqrt(_ACCEL_FACTOR * d / a_max))
    return np.asarray(t.max(axis=-1), dtype=np.float64)


def leg_time(a: Vec3, b: Vec3, v_max: Vec3, a_max: Vec3) -> float:
    """Estimated time of the straight leg from `a` to `b` (seconds)."""
    delta = np.subtract(np.asarray(b, dtype=np.float64), np.asarray(a, dtype=np.float64))
    return float(axis_time(delta, np.asarray(v_max), np.asarray(a_max)))
