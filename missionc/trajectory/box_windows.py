"""What the schedule requires of each drone, in waypoint indices.

Input: Mission IR, Plan IR and the scheduled specification's clauses (`NlpClauses`). Output:
per drone a `DroneWindows`: the waypoints pinned at the pad (before the first take-off, or
the whole mission for an idle or reserve drone), the waypoints parked on the ground (from
each landing to the next take-off), the plan's legs (the initial guess follows them) and the
box windows "inside box B for every sample between waypoints ka and kb": the holds of the
clauses (tr: each visit's target during its hold; rs: the station during each refill; hm:
home after the last landing) and the vehicle's hard "column" windows (no ρ): the take-off
and landing columns the autopilot flies vertically (`missionc.vehicle.takeoff_landing`), the
legs starting at the column's top and ending at the flare's start.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Box, Drone, Mission, Vec3
from missionc.ir.plan import Plan, Sortie
from missionc.ir.stl import ClauseKind
from missionc.trajectory.clauses import Hold, NlpClauses
from missionc.vehicle.clock import n_periods, periods_in
from missionc.vehicle.takeoff_landing import (
    SortieColumns,
    climb_point,
    flare_point,
    landing_spot,
    sortie_columns,
)

FloatArray = NDArray[np.float64]
Parked = tuple[int, int, Vec3]
"""Waypoints [ka, kb] fixed at a point with zero velocity."""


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
    parked: tuple[Parked, ...] = ()
    """Waypoint ranges [ka, kb] fixed at a point with zero velocity: on the ground at the
    landing spot from each landing to the next take-off (or the horizon after the last)."""

    @property
    def idle(self) -> bool:
        return not self.legs


def _column_windows(sortie: int, cols: SortieColumns) -> list[BoxWindow]:
    """The vehicle's columns of one sortie as hard windows of the NLP."""
    return [BoxWindow("column", c.name, c.box, c.ka, c.kb, sortie, hard=True) for c in cols.columns]


HOLD_KINDS = {ClauseKind.TR: "target", ClauseKind.RS: "station", ClauseKind.HM: "home"}
"""The window kind of each clause kind that holds a drone in a box."""


def _sortie_holds(
    holds: tuple[Hold, ...], starts: list[int], sorties: tuple[Sortie, ...]
) -> list[list[BoxWindow]]:
    """The holds of one drone as soft windows, grouped by the sortie they fall in (the one
    that took off last at the hold's start), in time order."""
    groups: list[list[BoxWindow]] = [[] for _ in sorties]
    for h in sorted(holds, key=lambda h: h.ka):
        i = max(bisect.bisect_right(starts, h.ka) - 1, 0)
        kind = HOLD_KINDS.get(h.kind, h.kind.value)
        groups[i].append(BoxWindow(kind, h.region, h.box, h.ka, h.kb, sorties[i].index))
    return groups


def _late(mission: Mission, drone: Drone) -> MissionError:
    return MissionError(
        [
            Diagnostic(
                "MC404",
                f"the plan of `{drone.name}` runs past the horizon of {mission.timing.horizon:g} s",
                drone.span,
                hint="the plan and the mission must have the same horizon",
            )
        ]
    )


def _parked(mission: Mission, drone: Drone, sorties: tuple[Sortie, ...]) -> list[Parked]:
    """On the ground at the landing spot from each landing to the next take-off (or the
    horizon after the last sortie)."""
    T, N = mission.timing.period, n_periods(mission.timing)
    out: list[Parked] = []
    for i, s in enumerate(sorties):
        k_next = periods_in(sorties[i + 1].takeoff, T) if i + 1 < len(sorties) else N
        out.append((periods_in(s.land, T), k_next, landing_spot(mission, drone, s.end_station)))
    return out


def drone_windows(mission: Mission, plan: Plan, clauses: NlpClauses, drone: Drone) -> DroneWindows:
    """The windows, legs and guess anchors of one drone (idle when the plan has no sortie):
    the vehicle's columns and the clauses' holds of each sortie, the plan's legs."""
    T = mission.timing.period
    N = n_periods(mission.timing)
    sorties: tuple[Sortie, ...] = ()
    for dp in plan.drones:
        if dp.drone == drone.name:
            sorties = dp.sorties
    if not sorties:
        return DroneWindows(drone.name, drone.pad, N, (), ())
    starts = [periods_in(s.takeoff, T) for s in sorties]
    holds = _sortie_holds(clauses.holds.get(drone.name, ()), starts, sorties)
    windows: list[BoxWindow] = []
    legs: list[Leg] = []
    here = drone.pad
    for s, k_here, sortie_holds in zip(sorties, starts, holds, strict=True):
        spot = landing_spot(mission, drone, s.end_station)
        k_land = periods_in(s.land, T)
        k_first = periods_in(s.visits[0].start, T) if s.visits else k_land
        k_last = periods_in(s.visits[-1].end, T) if s.visits else k_here
        cols = sortie_columns(mission, drone, here, spot, k_here, k_land, k_first, k_last)
        k_climb, k_flare = cols.k_climb, cols.k_flare
        windows.extend(_column_windows(s.index, cols))
        windows.extend(sortie_holds)
        if k_climb > k_here:
            top = climb_point(mission, here)
            legs.append(Leg(here, top, k_here, k_climb, s.index))
            here, k_here = top, k_climb
        for v in s.visits:
            centre = mission.target(v.target).box.center
            ka, kb = periods_in(v.start, T), periods_in(v.end, T)
            legs.append(Leg(here, centre, k_here, ka, s.index))
            here, k_here = centre, kb
        if k_flare < k_land:
            flare = flare_point(mission, spot)
            legs.append(Leg(here, flare, k_here, k_flare, s.index))
            here, k_here = flare, k_flare
        legs.append(Leg(here, spot, k_here, k_land, s.index))
        here = spot
    if any(w.kb > N or w.ka < 0 for w in windows) or any(g.kb > N for g in legs):
        raise _late(mission, drone)
    return DroneWindows(
        drone.name,
        drone.pad,
        starts[0],
        tuple(windows),
        tuple(legs),
        parked=tuple(_parked(mission, drone, sorties)),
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


def all_windows(mission: Mission, plan: Plan, clauses: NlpClauses) -> dict[str, DroneWindows]:
    """Windows of every drone of the mission (reserves and unassigned drones are idle)."""
    return {d.name: drone_windows(mission, plan, clauses, d) for d in mission.drones}
