"""What every kind of event produces, and the pieces the kinds share.

`Applied` is an event applied to a built plan (the input of reassignment and merging);
`leg_seconds` the flight time of one leg around the obstacles, `with_homes` drones given a new
home, `final_sortie` a sortie made its drone's last, `candidates` the drones that can take new
work after the event.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection, Mapping
from dataclasses import dataclass

import numpy as np

from missionc.assign.legs import detour
from missionc.ir.events import Event
from missionc.ir.mission import DroneRole, Mission, Vec3
from missionc.ir.plan import DronePlan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.replan.fleet_state import DroneState, position_at
from missionc.replan.reassign import Candidate
from missionc.trajectory.guess import obstacle_set
from missionc.vehicle.clock import ceil_to_period, floor_to_period
from missionc.vehicle.legtime import travel_time
from missionc.vehicle.takeoff_landing import landing_spot

LANDED_TOLERANCE = 0.1
"""m: how far outside its station's box a trajectory may be and still count as landed there."""


@dataclass(frozen=True, slots=True)
class Applied:
    """The event applied. `kept` is per drone the sorties kept (cut at the event);
    `targets` the targets to reassign, `origin` (target, drone that had it) for each;
    `candidates` the drones that can take them; `failed` the drone lost (if any); `closed`
    the stations no new sortie may use; `cancelled` (drone, sortie index) and `retimed`
    (drone, sortie index, old landing, new landing); `rewritten` the drone whose own plan
    the event rewrote (the failed or delayed one: a wider reassignment leaves it as it is);
    `t_pin` the waypoint time up to which every trajectory is kept."""

    event: Event
    time: float
    mission: Mission
    kept: tuple[DronePlan, ...]
    targets: tuple[str, ...]
    origin: tuple[tuple[str, str], ...]
    candidates: tuple[Candidate, ...]
    failed: str | None
    states: tuple[DroneState, ...]
    cancelled: tuple[tuple[str, int], ...]
    retimed: tuple[tuple[str, int, float, float], ...]
    closed: tuple[str, ...] = ()
    rewritten: str | None = None

    @property
    def t_pin(self) -> float:
        return floor_to_period(self.time, self.mission.timing.period)


def leg_seconds(mission: Mission, drone: str, a: Vec3, b: Vec3) -> float:
    """Seconds from rest at `a` to rest at `b` over the obstacles, as `LegTable.times` times
    the leg: `travel_time` of its pieces (one for a straight leg; over the top, the estimate
    of the summed per-axis travel of its climb, level flight and descent)."""
    d = mission.drone(drone)
    pts = detour(np.asarray(a), np.asarray(b), obstacle_set(mission))
    pieces = np.diff(np.stack(pts), axis=0)
    return float(travel_time(pieces, np.asarray(d.v_max), np.asarray(d.a_max)))


def with_homes(mission: Mission, homes: Mapping[str, str]) -> Mission:
    """`mission` with the drones of `homes` ending their day in the station given."""
    if not homes:
        return mission
    drones = tuple(
        dataclasses.replace(d, home=homes[d.name]) if d.name in homes else d for d in mission.drones
    )
    return dataclasses.replace(mission, drones=drones)


def final_sortie(s: Sortie) -> Sortie:
    """A sortie that is now its drone's last (no refill after it)."""
    return dataclasses.replace(s, refill_end=s.land)


def candidates(
    mission: Mission,
    plans: tuple[DronePlan, ...],
    traj: Trajectory,
    exclude: str | None,
    t: float,
    reserve_delay: float,
    *,
    closed: Collection[str] = (),
) -> tuple[Candidate, ...]:
    """Drones that can fly more sorties: after their last kept landing (at a station) and a
    refill; a drone with no sortie from its pad at t (an active drone) or at t +
    `reserve_delay` (a reserve waiting on the ground). A drone on the ground in a `closed`
    station takes no more work. A drone stands where its trajectory lands it; after a landing
    the trajectory does not fly (a redirected sortie), at the station's landing spot."""
    timing = mission.timing
    stations = {s.name for s in mission.stations} - set(closed)
    by_name = {p.drone: p.sorties for p in plans}
    out = []
    for d in mission.drones:
        if d.name == exclude:
            continue
        sorties = by_name.get(d.name, ())
        if sorties:
            last = sorties[-1]
            if last.end_station not in stations:
                continue
            ready = max(
                ceil_to_period(last.land + timing.t_refill, timing.period),
                ceil_to_period(t, timing.period),
            )
            pad = position_at(traj.drone(d.name), timing.period, timing.sample_period, last.land)
            box = mission.station(last.end_station).box
            if not all(
                lo - LANDED_TOLERANCE <= x <= hi + LANDED_TOLERANCE
                for x, lo, hi in zip(pad, box.lo, box.hi, strict=True)
            ):
                pad = landing_spot(mission, d, last.end_station)
            pad = (
                float(np.clip(pad[0], box.lo[0], box.hi[0])),
                float(np.clip(pad[1], box.lo[1], box.hi[1])),
                float(np.clip(pad[2], box.lo[2], box.hi[2])),
            )
            out.append(Candidate(d.name, last.end_station, pad, ready))
        elif d.start in stations:
            wait = reserve_delay if d.role is DroneRole.RESERVE else 0.0
            out.append(Candidate(d.name, d.start, d.pad, ceil_to_period(t + wait, timing.period)))
    return tuple(out)
