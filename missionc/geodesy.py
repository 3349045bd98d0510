"""WGS84 ↔ the mission's local frame: east, north metres and heights above the origin.

Input: the origin (latitude, longitude in degrees, altitude above mean sea level in metres)
and points as latitude, longitude, altitude (or east, north, up). Output: the other form.
One convention, used by the checker (surveyed towers and stations) and by every emitter:
east and north come from `pymap3d` (geodetic ↔ ENU at the point's own height), and up is the
altitude above the origin's (flat-earth heights: an altitude AMSL is `origin.alt + up`, as
an autopilot flies it), so the two directions are each other's inverse.
"""

from __future__ import annotations

import numpy as np
import pymap3d
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def to_local(
    origin: tuple[float, float, float], lat: FloatArray, lon: FloatArray, alt: FloatArray
) -> FloatArray:
    """Points [K] of latitude, longitude (degrees) and altitude AMSL → [K, 3] east, north,
    up metres from `origin` (lat, lon, alt)."""
    lat0, lon0, alt0 = origin
    a = np.asarray(alt, dtype=np.float64)
    e, n, _u = pymap3d.geodetic2enu(
        np.asarray(lat, dtype=np.float64),
        np.asarray(lon, dtype=np.float64),
        a,
        lat0,
        lon0,
        alt0,
        deg=True,
    )
    return np.column_stack(
        (
            np.atleast_1d(np.asarray(e, dtype=np.float64)),
            np.atleast_1d(np.asarray(n)),
            np.atleast_1d(a - alt0),
        )
    )


def to_geodetic(
    origin: tuple[float, float, float], enu: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Points [K, 3] east, north, up → (latitude [K], longitude [K] in degrees, altitude
    AMSL [K]); the inverse of `to_local`."""
    lat0, lon0, alt0 = origin
    p = np.atleast_2d(np.asarray(enu, dtype=np.float64))
    lat, lon, _h = pymap3d.enu2geodetic(p[:, 0], p[:, 1], p[:, 2], lat0, lon0, alt0, deg=True)
    return (
        np.atleast_1d(np.asarray(lat, dtype=np.float64)),
        np.atleast_1d(np.asarray(lon, dtype=np.float64)),
        alt0 + p[:, 2],
    )
