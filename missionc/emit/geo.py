"""Local ENU metres ↔ WGS84 at the mission origin, at the resolution MAVLink transmits.

Input: `Origin` and positions [K, 3] (east, north, up). Output: latitude and longitude as
integers of 1e-7 degree and altitudes in metres; `quantise` maps positions to the points the
vehicle will really receive, so the autopilot path model flies the transmitted coordinates.
The up axis is taken as height above the origin's level (flat-earth heights, as the mission
describes them); latitude and longitude come from `pymap3d.enu2geodetic`.
"""

from __future__ import annotations

import numpy as np
import pymap3d
from numpy.typing import NDArray

from missionc.ir.mission import Origin

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def to_geodetic(origin: Origin, enu: FloatArray) -> tuple[IntArray, IntArray, FloatArray]:
    """Positions [K, 3] → (lat_e7 [K], lon_e7 [K], altitude AMSL [K])."""
    p = np.atleast_2d(np.asarray(enu, dtype=np.float64))
    lat, lon, _h = pymap3d.enu2geodetic(
        p[:, 0], p[:, 1], p[:, 2], origin.lat, origin.lon, origin.alt, deg=True
    )
    lat_e7 = np.rint(np.asarray(lat, dtype=np.float64) * 1e7).astype(np.int64)
    lon_e7 = np.rint(np.asarray(lon, dtype=np.float64) * 1e7).astype(np.int64)
    return lat_e7, lon_e7, origin.alt + p[:, 2]


def to_enu(origin: Origin, lat_e7: IntArray, lon_e7: IntArray, alt_amsl: FloatArray) -> FloatArray:
    """Inverse of `to_geodetic`: (lat_e7, lon_e7, altitude AMSL) → positions [K, 3]."""
    alt = np.asarray(alt_amsl, dtype=np.float64)
    up = alt - origin.alt
    # enu2geodetic was evaluated at height `up` above the origin; use the same height back.
    e, n, _u = pymap3d.geodetic2enu(
        np.asarray(lat_e7, dtype=np.float64) / 1e7,
        np.asarray(lon_e7, dtype=np.float64) / 1e7,
        origin.alt + up,
        origin.lat,
        origin.lon,
        origin.alt,
        deg=True,
    )
    return np.column_stack((np.asarray(e, dtype=np.float64), np.asarray(n, dtype=np.float64), up))


def quantise(origin: Origin, enu: FloatArray, alt_decimals: int = 3) -> FloatArray:
    """The positions a vehicle receives: 1e-7 degree and `alt_decimals` of a metre."""
    lat_e7, lon_e7, alt = to_geodetic(origin, enu)
    return to_enu(origin, lat_e7, lon_e7, np.round(alt, alt_decimals))
