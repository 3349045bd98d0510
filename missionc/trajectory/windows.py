"""What the schedule requires of each drone, in waypoint indices.

Input: Mission IR and Plan IR. Output: per drone a `DroneWindows`: the waypoints pinned at
the pad (before the first take-off, or the whole mission for an idle or reserve drone) and
the box windows "inside box B for every sample between waypoints ka and kb": each visit's
target during its hold, and the end station from each landing until the next take-off (or
the horizon after the last sortie: the drone stays home).

The autopilot takes off and lands vertically (`missionc.emit.waypoints`), so each sortie also
gets hard "column" windows (no ρ): from the take-off until `k_climb` the drone stays within
`column_half_width` of the take-off spot horizontally, and at `k_climb` it has climbed the
firmware's minimum take-off climb (`profile_for(export.firmware).min_takeoff_climb`); over the
last `LAND_FLARE` metres before the landing it stays in the column over the landing spot, and
it lands at that spot. `k_climb` and the flare's start come from the leg-time estimate of the
vertical move at the lower of the drone's and the firmware's vertical speeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic, MissionError
from missionc.emit.waypoints import LAND_FLARE
from missionc.ir.mission import Box, Drone, Mission, Vec3
from missionc.ir.plan import Plan, Sortie
from missionc.ir.span import Span
from missionc.vehicle.clock import n_periods, periods, periods_in
from missionc.vehicle.firmware import profile_for
from missionc.vehicle.legtime import axis_time

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class BoxWindow:
    """Inside `box` at every sample of waypoint indices [ka, kb]; `kind` target, station, home,
    or column (take-off climb and landing flare). A `hard` window is a constraint of the NLP
    (at every dense sample, no ρ); the others bound ρ by their inside margins."""

    kind: str
    name: str
    box: Box
    ka: int
    kb: int
    sortie: int
    span: Span | None = None
    hard: bool = False


@dataclass(frozen=True, slots=True)
class Leg:
    """Flight from `a` (reached at waypoint ka) to `b` (reached at kb)."""

    a: Vec3
    b: Vec3
    ka: int
    kb: int
    sortie: int


@dataclass(frozen=True, slots=True)
class DroneWindows:
    drone: str
    pad: Vec3
    pinned_until: int
    """Waypoints 0..pinned_until stay at the pad with zero velocity (N for an idle drone)."""
    windows: tuple[BoxWindow, ...]
    legs: tuple[Leg, ...]
    """In time order; between two legs (and after the last) the drone holds the end point."""
    prefix: tuple[tuple[Vec3, ...], tuple[Vec3, ...]] | None = None
    """Optional pinned prefix (positions, velocities of waypoints 0..pinned_until): when set,
    those waypoints are fixed to it instead of the pad (a replan keeps the past; `pad` is
    then the prefix's last position)."""
    parked: tuple[tuple[int, int, Vec3], ...] = ()
    """Waypoint ranges [ka, kb] fixed at a point with zero velocity: on the ground at the
    landing spot from each landing to the next take-off (or the horizon after the last)."""

    @property
    def idle(self) -> bool:
        return not self.legs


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


CLIMB_MARGIN = 0.05
"""m: the column's climb and flare heights are reached with this much to spare (solver noise)."""


MARGIN_TOLERANCE_CAP = 1.0
"""m: the most of `export.path_tolerance` the NLP's margins make room for. A coarser tolerance
cannot be absorbed by margins (Γ + 2·tol would not fit the geometry); emission's exact check of
the autopilot path (MC501) then reports it."""


def autopilot_margin(mission: Mission) -> float:
    """How far the autopilot's straight legs may stray from the trajectory, as the NLP's
    margins account for it: the path tolerance, at most `MARGIN_TOLERANCE_CAP`."""
    return min(mission.export.path_tolerance, MARGIN_TOLERANCE_CAP)


COLUMN_TOLERANCE_CAP = 0.4
"""m: tolerances above this give the columns the half-width of this one (0.1 m)."""


def column_half_width(mission: Mission) -> float:
    """Half-width of the take-off and landing columns: a quarter of the path tolerance, so the
    column's corners (and the landing point, also in it) stay within the tolerance of the spot
    that the waypoint reduction measures from (at most 0.1 m: a column, not a corridor)."""
    return min(mission.export.path_tolerance, COLUMN_TOLERANCE_CAP) / 4.0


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


def _column(mission: Mission, spot: Vec3, z_lo: float, z_hi: float) -> Box:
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


def _sortie_columns(
    mission: Mission,
    drone: Drone,
    s: Sortie,
    k_to: int,
    k_first: int,
    k_last: int,
    start: Vec3,
    spot: Vec3,
) -> tuple[list[BoxWindow], int, int]:
    """Hard column windows of one sortie taking off at `start` and landing at `spot`, and the
    waypoints `k_climb` (climbed) and `k_flare` (start of the vertical landing flare)."""
    T = mission.timing.period
    ws = mission.workspace
    climb = climb_height(mission)
    k_land = periods_in(s.land, T)
    k_climb = min(k_to + climb_periods(mission, drone), k_first - 1)
    flare = LAND_FLARE + CLIMB_MARGIN
    w = column_half_width(mission)
    k_flare = max(k_land - flare_periods(mission, drone), k_last + 1)
    out: list[BoxWindow] = []
    if k_climb > k_to:
        top = start[2] + climb
        out.append(
            BoxWindow(
                "column",
                "take-off",
                _column(mission, start, ws.lo[2], ws.hi[2]),
                k_to,
                k_climb,
                s.index,
                drone.span,
                True,
            )
        )
        out.append(
            BoxWindow(
                "column",
                "take-off climb",
                _column(mission, start, top, ws.hi[2]),
                k_climb,
                k_climb,
                s.index,
                drone.span,
                True,
            )
        )
    if k_flare < k_land:
        out.append(
            BoxWindow(
                "column",
                "landing flare",
                _column(mission, spot, spot[2] + w + flare, ws.hi[2]),
                k_flare,
                k_flare,
                s.index,
                drone.span,
                True,
            )
        )
        out.append(
            BoxWindow(
                "column",
                "landing",
                _column(mission, spot, ws.lo[2], ws.hi[2]),
                k_flare,
                k_land,
                s.index,
                drone.span,
                True,
            )
        )
        out.append(
            BoxWindow(
                "column",
                "touch-down",
                _column(mission, spot, ws.lo[2], spot[2] + w),
                k_land,
                k_land,
                s.index,
                drone.span,
                True,
            )
        )
    return out, (k_climb if k_climb > k_to else k_to), (k_flare if k_flare < k_land else k_land)


def drone_windows(mission: Mission, plan: Plan, drone: Drone) -> DroneWindows:
    """The windows, legs and guess anchors of one drone (idle when the plan has no sortie)."""
    T = mission.timing.period
    N = n_periods(mission.timing)
    sorties: tuple[Sortie, ...] = ()
    for dp in plan.drones:
        if dp.drone == drone.name:
            sorties = dp.sorties
    if not sorties:
        return DroneWindows(drone.name, drone.pad, N, (), ())
    windows: list[BoxWindow] = []
    legs: list[Leg] = []
    here = drone.pad
    for i, s in enumerate(sorties):
        k_here = periods_in(s.takeoff, T)
        spot = landing_spot(mission, drone, s.end_station)
        k_land = periods_in(s.land, T)
        k_first = periods_in(s.visits[0].start, T) if s.visits else k_land
        k_last = periods_in(s.visits[-1].end, T) if s.visits else k_here
        cols, k_climb, k_flare = _sortie_columns(
            mission, drone, s, k_here, k_first, k_last, here, spot
        )
        windows.extend(cols)
        if k_climb > k_here:
            top = (here[0], here[1], here[2] + climb_height(mission) + CLIMB_MARGIN)
            legs.append(Leg(here, top, k_here, k_climb, s.index))
            here, k_here = top, k_climb
        for v in s.visits:
            target = mission.target(v.target)
            ka, kb = periods_in(v.start, T), periods_in(v.end, T)
            windows.append(BoxWindow("target", v.target, target.box, ka, kb, s.index, target.span))
            legs.append(Leg(here, target.box.center, k_here, ka, s.index))
            here, k_here = target.box.center, kb
        if k_flare < k_land:
            w = column_half_width(mission)
            flare: Vec3 = (spot[0], spot[1], spot[2] + w + LAND_FLARE + 3 * CLIMB_MARGIN)
            legs.append(Leg(here, flare, k_here, k_flare, s.index))
            here, k_here = flare, k_flare
        legs.append(Leg(here, spot, k_here, k_land, s.index))
        k_next = periods_in(sorties[i + 1].takeoff, T) if i + 1 < len(sorties) else N
        station = mission.station(s.end_station)
        windows.append(
            BoxWindow("station", s.end_station, station.box, k_land, k_next, s.index, station.span)
        )
        here = spot
    home = mission.home_box(drone)
    last = sorties[-1]
    if home != mission.station(last.end_station).box:
        k_land = periods_in(last.land, T)
        windows.append(BoxWindow("home", drone.home, home, k_land, N, last.index, drone.span))
    late = [w for w in windows if w.kb > N or w.ka < 0] + [g for g in legs if g.kb > N]
    if late:
        raise MissionError(
            [
                Diagnostic(
                    "MC404",
                    f"the plan of `{drone.name}` runs past the horizon of "
                    f"{mission.timing.horizon:g} s",
                    drone.span,
                    hint="the plan and the mission must have the same horizon",
                )
            ]
        )
    parked: list[tuple[int, int, Vec3]] = []
    for i, s in enumerate(sorties):
        k_next = periods_in(sorties[i + 1].takeoff, T) if i + 1 < len(sorties) else N
        parked.append((periods_in(s.land, T), k_next, landing_spot(mission, drone, s.end_station)))
    return DroneWindows(
        drone.name,
        drone.pad,
        periods_in(sorties[0].takeoff, T),
        tuple(windows),
        tuple(legs),
        parked=tuple(parked),
    )


def fixed_waypoints(w: DroneWindows, n: int) -> NDArray[np.bool_]:
    """[n+1]: True at the parked waypoints of `w` (the pinned start is not included)."""
    out = np.zeros(n + 1, dtype=bool)
    for ka, kb, _p in w.parked:
        out[ka : kb + 1] = True
    return out


def parked_samples(w: DroneWindows, n: int, per: int) -> tuple[NDArray[np.bool_], FloatArray]:
    """Dense samples that sit still on a parked point: mask [n·per+1] and positions [.., 3]
    (NaN elsewhere). A sample between two waypoints is parked when both ends are (the same
    range: the primitive between two rests at one point stays there)."""
    mask = np.zeros(n * per + 1, dtype=bool)
    pos = np.full((n * per + 1, 3), np.nan)
    for ka, kb, p in w.parked:
        mask[ka * per : kb * per + 1] = True
        pos[ka * per : kb * per + 1] = np.asarray(p)[None, :]
    return mask, pos


def all_windows(mission: Mission, plan: Plan) -> dict[str, DroneWindows]:
    """Windows of every drone of the mission (reserves and unassigned drones are idle)."""
    return {d.name: drone_windows(mission, plan, d) for d in mission.drones}
