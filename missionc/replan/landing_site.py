"""Where a drone that fails with `land_here` comes down: a landing site of its own.

Input: the Mission, the drone and the point above which it stops. Output: a Station (the
site, named `<drone>_landed`) on the ground as near under the point as it can be.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from missionc.ir.mission import Box, Mission, Station, Vec3
from missionc.vehicle.autopilot_path import autopilot_margin
from missionc.vehicle.takeoff_landing import landing_spot

LANDING_SITE_HALF = 0.5
"""Half width (m) of the landing site box of a LAND_HERE failure."""
SITE_STEP = 0.5
SITE_RINGS = 120
"""A LAND_HERE site is searched on rings SITE_STEP apart, up to SITE_RINGS · SITE_STEP m."""
SITE_MARGIN = 0.5
"""m kept between a site's descent column and an obstacle, beyond ε and the path tolerance."""


def _others_on_the_ground(mission: Mission, drone: str) -> npt.NDArray[np.float64]:
    """(x, y) of every pad and landing spot of the drones but `drone`."""
    ground = [d.pad[:2] for d in mission.drones if d.name != drone]  # where others stand
    ground += [
        landing_spot(mission, d, st.name)[:2]
        for d in mission.drones
        for st in mission.stations
        if d.name != drone and st.name != d.start
    ]
    return np.asarray(ground, dtype=np.float64).reshape(-1, 2)


def landing_site(mission: Mission, drone: str, p: Vec3) -> Station:
    """A landing site (a station of its own) on the ground as near under `p` as it can be:
    the nearest point (rings of `SITE_STEP`, 16 bearings) inside the workspace whose column
    from the ground to above `p` clears every obstacle (a drone above the wire must not
    descend onto it), and every pad and landing spot of the other drones by the planned
    separation. Straight under `p` when nothing is in the way, clamped to the workspace when
    nothing is clear."""
    ws, h = mission.workspace, LANDING_SITE_HALF
    gap = mission.safety.epsilon + autopilot_margin(mission) + SITE_MARGIN
    gamma = mission.safety.separation + 2 * autopilot_margin(mission)
    lo = np.asarray([o.box.lo for o in mission.obstacles], dtype=np.float64).reshape(-1, 3)
    hi = np.asarray([o.box.hi for o in mission.obstacles], dtype=np.float64).reshape(-1, 3)
    pads = _others_on_the_ground(mission, drone)
    top = max(p[2], ws.lo[2] + 2 * h) + gap

    def clear(x: float, y: float) -> bool:
        if not (ws.lo[0] + h <= x <= ws.hi[0] - h and ws.lo[1] + h <= y <= ws.hi[1] - h):
            return False
        c_lo = np.array([x - h - gap, y - h - gap, ws.lo[2]])
        c_hi = np.array([x + h + gap, y + h + gap, top])
        if len(lo) and bool(np.any(np.all((lo < c_hi) & (hi > c_lo), axis=1))):
            return False
        return not len(pads) or float(np.min(np.hypot(*(pads - [x, y]).T))) >= gamma + h

    x, y = p[0], p[1]
    found = clear(x, y)
    for ring in range(1, SITE_RINGS + 1):
        if found:
            break
        r = ring * SITE_STEP
        for k in range(16):
            a = 2 * math.pi * k / 16
            cx, cy = p[0] + r * math.cos(a), p[1] + r * math.sin(a)
            if clear(cx, cy):
                x, y, found = cx, cy, True
                break
    x = min(max(x, ws.lo[0] + h), ws.hi[0] - h)
    y = min(max(y, ws.lo[1] + h), ws.hi[1] - h)
    z0 = ws.lo[2]
    box = Box((x - h, y - h, z0), (x + h, y + h, z0 + 2 * h))
    return Station(f"{drone}_landed", box, mission.drone(drone).span)
