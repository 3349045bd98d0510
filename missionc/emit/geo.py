"""Local ENU metres ↔ WGS84 at the mission origin, at the resolution MAVLink transmits.

Input: `Origin` and positions [K, 3] (east, north, up). Output: latitude and longitude as
integers of 1e-7 degree and altitudes in metres; `quantise` maps positions to the points the
vehicle will really receive, so the autopilot path model flies the transmitted coordinates.
The up axis is height above the origin's level (flat-earth heights, as the mission describes
them); the conversion is `missionc.geodesy`'s, the checker's too.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc import geodesy
from missionc.ir.mission import Origin

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _o(origin: Origin) -> tuple[float, float, float]:
    return origin.lat, origin.lon, origin.alt


def to_geodetic(origin: Origin, enu: FloatArray) -> tuple[IntArray, IntArray, FloatArray]:
    """Positions [K, 3] → (lat_e7 [K], lon_e7 [K], altitude AMSL [K])."""
    lat, lon, alt = geodesy.to_geodetic(_o(origin), enu)
    lat_e7 = np.rint(lat * 1e7).astype(np.int64)
    lon_e7 = np.rint(lon * 1e7).astype(np.int64)
    return lat_e7, lon_e7, alt


def to_enu(origin: Origin, lat_e7: IntArray, lon_e7: IntArray, alt_amsl: FloatArray) -> FloatArray:
    """Inverse of `to_geodetic`: (lat_e7, lon_e7, altitude AMSL) → positions [K, 3]."""
    return geodesy.to_local(
        _o(origin),
        np.asarray(lat_e7, dtype=np.float64) / 1e7,
        np.asarray(lon_e7, dtype=np.float64) / 1e7,
        np.asarray(alt_amsl, dtype=np.float64),
    )


def quantise(origin: Origin, enu: FloatArray, alt_decimals: int = 3) -> FloatArray:
    """The positions a vehicle receives: 1e-7 degree and `alt_decimals` of a metre."""
    lat_e7, lon_e7, alt = to_geodetic(origin, enu)
    return to_enu(origin, lat_e7, lon_e7, np.round(alt, alt_decimals))
