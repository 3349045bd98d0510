"""`<drone>/trajectory.csv`: the dense trajectory at T_s in fixed-point text.

Input: sample times [K] and one drone's positions, velocities, accelerations [K, 3].
Output: bytes: header `t,x,y,z,vx,vy,vz,ax,ay,az`, then one row per sample; times with 3
decimals (ms), the rest with 6 (µm, µm/s, µm/s²); LF line endings; no minus zero.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

HEADER = "t,x,y,z,vx,vy,vz,ax,ay,az"

FloatArray = NDArray[np.float64]


def write_trajectory_csv(
    times: FloatArray, pos: FloatArray, vel: FloatArray, acc: FloatArray
) -> bytes:
    """The CSV file of one drone."""
    data = np.column_stack((pos, vel, acc))
    data = np.where(np.abs(data) < 5e-7, 0.0, data)  # no "-0.000000"
    t = np.where(np.abs(times) < 5e-4, 0.0, times)
    if not (np.all(np.isfinite(data)) and np.all(np.isfinite(t))):
        raise ValueError("trajectory samples must be finite")
    fmt = "%.3f" + ",%.6f" * 9
    rows = [fmt % (t[k], *data[k]) for k in range(t.shape[0])]
    return ("\n".join([HEADER, *rows]) + "\n").encode("ascii")
