"""Take-off and landing: the vertical columns the firmware flies, and where each drone lands.

Input: the mission (its firmware profile, path tolerance, stations, drones). Output: the
height of the take-off climb and of the landing flare, the whole periods each lasts at the
lower of the drone's and the firmware's vertical speeds (leg-time estimate), the column boxes
over a spot, each sortie's column windows in waypoint indices, and the landing spot of a
drone in a station. The assignment times its trips with these, the trajectory NLP holds the
drone in the columns, and a replan lands drones on the same spots.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from missionc.ir.mission import Box, Drone, Mission, Vec3
from missionc.vehicle.autopilot_path import LAND_FLARE, autopilot_margin, column_half_width
from missionc.vehicle.clock import periods
from missionc.vehicle.firmware import profile_for
from missionc.vehicle.legtime import axis_time

CLIMB_MARGIN = 0.05
"""m: the column's climb and flare heights are reached with this much to spare (solver noise)."""


def _vertical_periods(mission: Mission, drone: Drone, height: float, speed: float) -> int:
    """Whole periods to move `height` vertically at most at `speed` (leg-time estimate)."""
    v = np.array([1.0, 1.0, min(drone.v_max[2], speed)])
    a = np.asarray(drone.a_max, dtype=np.float64)
    secs = axis_time(np.array([0.0, 0.0, height]), v, a)
    return int(periods(float(secs), mission.timing.period))


def climb_periods(mission: Mission, drone: Drone) -> int:
    """Periods the take-off column lasts (the firmware's climb at its take-off speed)."""
    prof = profile_for(mission.export.firmware)
    return _vertical_periods(mission, drone, climb_height(mission), prof.takeoff_speed)


def flare_periods(mission: Mission, drone: Drone) -> int:
    """Periods the landing column lasts (`LAND_FLARE` at the firmware's landing speed)."""
    prof = profile_for(mission.export.firmware)
    return _vertical_periods(mission, drone, LAND_FLARE + CLIMB_MARGIN, prof.descent[1])


def column_box(mission: Mission, spot: Vec3, z_lo: float, z_hi: float) -> Box:
    """The column over `spot` (half-width `column_half_width`) from height z_lo to z_hi."""
    w = column_half_width(mission)
    return Box((spot[0] - w, spot[1] - w, z_lo), (spot[0] + w, spot[1] + w, z_hi))


def climb_height(mission: Mission) -> float:
    """Height above the take-off spot the column leads to (the firmware's minimum climb)."""
    return profile_for(mission.export.firmware).min_takeoff_climb + CLIMB_MARGIN


def climb_top(mission: Mission) -> float:
    """Height above the take-off spot where the first leg of a sortie starts (the column's
    top, with a margin; `drone_windows` adds the same terms to the spot's height)."""
    return climb_height(mission) + CLIMB_MARGIN


def flare_top(mission: Mission) -> float:
    """Height above the landing spot where the last leg of a sortie ends (the flare's start;
    `drone_windows` adds the same terms to the spot's height)."""
    return column_half_width(mission) + LAND_FLARE + 3 * CLIMB_MARGIN


def climb_point(mission: Mission, spot: Vec3) -> Vec3:
    """Where the first leg of a sortie taking off at `spot` starts: above it at `climb_top`."""
    return (spot[0], spot[1], spot[2] + climb_height(mission) + CLIMB_MARGIN)


def flare_point(mission: Mission, spot: Vec3) -> Vec3:
    """Where the last leg of a sortie landing at `spot` ends: above it at `flare_top`."""
    w = column_half_width(mission)
    return (spot[0], spot[1], spot[2] + w + LAND_FLARE + 3 * CLIMB_MARGIN)


@dataclass(frozen=True, slots=True)
class Column:
    """Inside `box` at every sample of waypoints [ka, kb]: a hard constraint (no margin), the
    part of a sortie the firmware flies vertically by itself."""

    name: str
    box: Box
    ka: int
    kb: int


@dataclass(frozen=True, slots=True)
class SortieColumns:
    """The columns of one sortie, `k_climb` (the waypoint where the climb is done; the
    take-off's when there is no room for a column) and `k_flare` (where the landing flare
    starts; the landing's when there is no room)."""

    columns: tuple[Column, ...]
    k_climb: int
    k_flare: int


def sortie_columns(
    mission: Mission,
    drone: Drone,
    start: Vec3,
    spot: Vec3,
    k_takeoff: int,
    k_land: int,
    k_first: int,
    k_last: int,
) -> SortieColumns:
    """The columns of a sortie taking off at `start` (waypoint `k_takeoff`) and landing at
    `spot` (`k_land`), its first hold starting at `k_first` and its last ending at `k_last`:
    from the take-off until `k_climb` the drone stays in the column over `start` and at
    `k_climb` it has climbed `climb_height`; from `k_flare` it stays in the column over
    `spot`, `k_flare` being `LAND_FLARE` above it, and it lands within the half-width."""
    ws = mission.workspace
    k_climb = min(k_takeoff + climb_periods(mission, drone), k_first - 1)
    k_flare = max(k_land - flare_periods(mission, drone), k_last + 1)
    out: list[Column] = []

    def column(name: str, over: Vec3, z_lo: float, z_hi: float, ka: int, kb: int) -> None:
        out.append(Column(name, column_box(mission, over, z_lo, z_hi), ka, kb))

    if k_climb > k_takeoff:
        top = start[2] + climb_height(mission)
        column("take-off", start, ws.lo[2], ws.hi[2], k_takeoff, k_climb)
        column("take-off climb", start, top, ws.hi[2], k_climb, k_climb)
    if k_flare < k_land:
        w = column_half_width(mission)
        flare = LAND_FLARE + CLIMB_MARGIN
        column("landing flare", spot, spot[2] + w + flare, ws.hi[2], k_flare, k_flare)
        column("landing", spot, ws.lo[2], ws.hi[2], k_flare, k_land)
        column("touch-down", spot, ws.lo[2], spot[2] + w, k_land, k_land)
    return SortieColumns(
        tuple(out),
        k_climb if k_climb > k_takeoff else k_takeoff,
        k_flare if k_flare < k_land else k_land,
    )


LANDING_GRID = 25
"""Points per side of the grid a landing spot is chosen from."""


def landing_spot(mission: Mission, drone: Drone, station: str) -> Vec3:
    """Where `drone` lands in `station`: its pad at its own start station. Elsewhere, every
    drone based elsewhere has a spot of its own there, handed out to the drones that end their
    day there first (a failed drone at its landing site), then in mission order: the point
    of a grid over the station (mid-height) whose smaller margin is largest, its distance to
    the station's sides and its distance to the pads and spots already there less the planned
    separation (Γ + 2·autopilot margin). So two visitors never share a spot, whenever they
    come. Ties: nearer the centre, then smaller x, then y."""
    if station == drone.start:
        return drone.pad
    box = mission.station(station).box
    taken = [d.pad[:2] for d in mission.drones if d.start == station]
    lo, hi = np.asarray(box.lo[:2]), np.asarray(box.hi[:2])
    u = (np.arange(LANDING_GRID) + 0.5) / LANDING_GRID
    gx, gy = np.meshgrid(lo[0] + u * (hi[0] - lo[0]), lo[1] + u * (hi[1] - lo[1]), indexing="ij")
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    side = np.minimum(pts - lo, hi - pts).min(axis=1)
    centre = np.linalg.norm(pts - (lo + hi) / 2, axis=1)
    gamma = mission.safety.separation + 2 * autopilot_margin(mission)
    z = (box.lo[2] + box.hi[2]) / 2
    visitors = sorted(
        (k for k, d in enumerate(mission.drones) if d.start != station),
        key=lambda k: (mission.drones[k].home != station, k),
    )
    for k in visitors:
        other = mission.drones[k]
        score = side
        if taken:
            near = np.asarray(taken, dtype=np.float64).reshape(-1, 2)
            clear = np.linalg.norm(pts[:, None, :] - near[None, :, :], axis=2).min(axis=1)
            score = np.minimum(side, clear - gamma)
        best = min(
            range(len(pts)),
            key=lambda i: (-round(float(score[i]), 9), round(float(centre[i]), 9), *pts[i]),
        )
        spot = (float(pts[best][0]), float(pts[best][1]))
        if other.name == drone.name:
            return (spot[0], spot[1], float(z))
        taken.append(spot)
    raise ValueError(f"drone `{drone.name}` is not in the mission")
