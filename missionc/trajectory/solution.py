"""From the solver's waypoint arrays to dense samples and to the Trajectory IR.

Input: waypoint positions and velocities [N+1, 3] of one drone. Output: its dense positions
at T_s (`dense_positions`) or its `DroneTrajectory` (`drone_ir`, fixed precision).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Mission
from missionc.ir.trajectory import DroneTrajectory
from missionc.vehicle.primitives import sample_arrays

FloatArray = NDArray[np.float64]


def dense_positions(mission: Mission, p: FloatArray, v: FloatArray) -> FloatArray:
    """Positions [K, 3] of the primitives through waypoints p, v [N+1, 3] at every T_s."""
    t = mission.timing
    return sample_arrays(p, v, t.period, t.sample_period)[1]


def drone_ir(name: str, p: FloatArray, v: FloatArray) -> DroneTrajectory:
    """The Trajectory IR of one drone from solver arrays (9 decimals, no negative zero)."""

    def rows(a: FloatArray) -> tuple[tuple[float, float, float], ...]:
        r = np.round(a, 9) + 0.0  # fixed precision, no negative zero
        return tuple((float(x), float(y), float(z)) for x, y, z in r)

    return DroneTrajectory(name, rows(p), rows(v))
