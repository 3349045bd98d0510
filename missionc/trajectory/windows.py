"""What the schedule requires of each drone, in waypoint indices.

Input: Mission IR and Plan IR. Output: per drone a `DroneWindows`: the waypoints pinned at
the pad (before the first take-off, or the whole mission for an idle or reserve drone) and
the box windows "inside box B for every sample between waypoints ka and kb": each visit's
target during its hold, and the end station from each landing until the next take-off (or
the horizon after the last sortie: the drone stays home).
"""

from __future__ import annotations

from dataclasses import dataclass

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Box, Drone, Mission, Vec3
from missionc.ir.plan import Plan, Sortie
from missionc.ir.span import Span


@dataclass(frozen=True, slots=True)
class BoxWindow:
    """Inside `box` at every sample of waypoint indices [ka, kb]; `kind` target or station."""

    kind: str
    name: str
    box: Box
    ka: int
    kb: int
    sortie: int
    span: Span | None = None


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

    @property
    def idle(self) -> bool:
        return not self.legs


def index(time: float, period: float) -> int:
    """Waypoint index of a plan time (plan times are multiples of T)."""
    k = round(time / period)
    if abs(k * period - time) > 1e-6 * max(1.0, period):
        raise ValueError(f"plan time {time} is not a multiple of the period {period}")
    return k


def n_periods(mission: Mission) -> int:
    return index(mission.timing.horizon, mission.timing.period)


def landing_spot(mission: Mission, drone: Drone, station: str) -> Vec3:
    """Where the guess lands `drone` in `station`: its pad at its own start station, else the
    point of the station (on a 5×5 grid, inset) farthest from the other drones' pads there."""
    if station == drone.start:
        return drone.pad
    box = mission.station(station).box
    pads = [d.pad for d in mission.drones if d.start == station and d.name != drone.name]
    z = (box.lo[2] + box.hi[2]) / 2
    best: tuple[float, float, float, Vec3] | None = None
    for i in range(5):
        for j in range(5):
            x = box.lo[0] + (0.2 + 0.15 * i) * (box.hi[0] - box.lo[0])
            y = box.lo[1] + (0.2 + 0.15 * j) * (box.hi[1] - box.lo[1])
            clear = min(((x - p[0]) ** 2 + (y - p[1]) ** 2) ** 0.5 for p in pads) if pads else 0.0
            centre = -(((x - box.center[0]) ** 2 + (y - box.center[1]) ** 2) ** 0.5)
            key = (clear, centre, -x, (x, y, z))
            if best is None or key[:3] > best[:3]:
                best = (key[0], key[1], key[2], (x, y, z))
    assert best is not None
    return best[3]


def drone_windows(mission: Mission, plan: Plan, drone: Drone) -> DroneWindows:
    """The windows, legs and guess anchors of one drone (idle when the plan has no sortie)."""
    T = mission.timing.period
    N = n_periods(mission)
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
        k_here = index(s.takeoff, T)
        for v in s.visits:
            target = mission.target(v.target)
            ka, kb = index(v.start, T), index(v.end, T)
            windows.append(BoxWindow("target", v.target, target.box, ka, kb, s.index, target.span))
            legs.append(Leg(here, target.box.center, k_here, ka, s.index))
            here, k_here = target.box.center, kb
        spot = landing_spot(mission, drone, s.end_station)
        k_land = index(s.land, T)
        legs.append(Leg(here, spot, k_here, k_land, s.index))
        k_next = index(sorties[i + 1].takeoff, T) if i + 1 < len(sorties) else N
        station = mission.station(s.end_station)
        windows.append(
            BoxWindow("station", s.end_station, station.box, k_land, k_next, s.index, station.span)
        )
        here = spot
    home = mission.home_box(drone)
    last = sorties[-1]
    if home != mission.station(last.end_station).box:
        k_land = index(last.land, T)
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
    return DroneWindows(
        drone.name, drone.pad, index(sorties[0].takeoff, T), tuple(windows), tuple(legs)
    )


def all_windows(mission: Mission, plan: Plan) -> dict[str, DroneWindows]:
    """Windows of every drone of the mission (reserves and unassigned drones are idle)."""
    return {d.name: drone_windows(mission, plan, d) for d in mission.drones}
