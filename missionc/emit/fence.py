"""The workspace as a geofence and the stations as rally points, in WGS84.

Input: the Mission. Output: a `Fence` (the workspace's footprint as an inclusion polygon in
1e-7 degree, counter-clockwise, its floor and ceiling above mean sea level) and one
`RallyPoint` per station (above its centre, at `rally_altitude`), which the `.plan` writer,
the run sheet and the maps share.

A rally point is where an autopilot flies on a return-to-launch: straight, at its altitude,
then down. That altitude is above every obstacle (towers and wires with their clearance) by
`RALLY_MARGIN`, so the straight line crosses the line above it, and below the fence ceiling by
`RALLY_MARGIN` where the workspace allows it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from missionc.emit.geo import to_geodetic
from missionc.ir.mission import Mission

RALLY_MARGIN = 2.0
"""m: a rally point's height above the highest obstacle, and its distance below the fence's
ceiling when the workspace has room for both."""


@dataclass(frozen=True, slots=True)
class Fence:
    """An inclusion polygon (lat, lon in 1e-7 degree, counter-clockwise, not closed) with a
    floor and a ceiling (m above mean sea level)."""

    vertices: tuple[tuple[int, int], ...]
    floor_amsl: float
    ceiling_amsl: float


@dataclass(frozen=True, slots=True)
class RallyPoint:
    """A station's rally point: lat, lon in 1e-7 degree and altitude above mean sea level."""

    station: str
    lat_e7: int
    lon_e7: int
    alt_amsl: float


def fence(mission: Mission) -> Fence:
    """The workspace box as a fence: its four corners (south-west first, counter-clockwise
    seen from above), its floor and its ceiling."""
    lo, hi = mission.workspace.lo, mission.workspace.hi
    corners = np.asarray(
        [(lo[0], lo[1], lo[2]), (hi[0], lo[1], lo[2]), (hi[0], hi[1], lo[2]), (lo[0], hi[1], lo[2])]
    )
    lat, lon, _alt = to_geodetic(mission.origin, corners)
    return Fence(
        tuple((int(a), int(b)) for a, b in zip(lat, lon, strict=True)),
        mission.origin.alt + lo[2],
        mission.origin.alt + hi[2],
    )


def rally_altitude(mission: Mission) -> float:
    """m above the origin: `RALLY_MARGIN` above the highest obstacle and the stations, and
    `RALLY_MARGIN` below the workspace's ceiling when there is room (else halfway)."""
    tops = [o.box.hi[2] for o in mission.obstacles] + [s.box.hi[2] for s in mission.stations]
    low = max(tops, default=mission.workspace.lo[2]) + RALLY_MARGIN
    high = mission.workspace.hi[2] - RALLY_MARGIN
    return low if low <= high else 0.5 * (max(tops, default=low) + mission.workspace.hi[2])


def rally_points(mission: Mission) -> tuple[RallyPoint, ...]:
    """One rally point above the centre of each station (sorted by station name)."""
    up = rally_altitude(mission)
    stations = sorted(mission.stations, key=lambda s: s.name)
    if not stations:
        return ()
    pts = np.asarray([(s.box.center[0], s.box.center[1], up) for s in stations])
    lat, lon, alt = to_geodetic(mission.origin, pts)
    return tuple(
        RallyPoint(s.name, int(lat[i]), int(lon[i]), round(float(alt[i]), 3))
        for i, s in enumerate(stations)
    )
