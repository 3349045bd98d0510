"""A station closes at time t: no take-off from it, no landing in it and no refill there after t.

Input: Mission, Plan, Trajectory and a STATION_CLOSED Event. Output: an `Applied` with the
closed station in `closed`:
- a sortie in flight at t that was to land in the closed station still installs what it has
  on board, then lands in the open station it reaches first (its landing is retimed);
- a drone on the ground in the closed station at t (landed, refilling or waiting there, a
  reserve included) stays there: it cannot be refilled, so it takes no more work;
- every drone's first sortie that would take off from or land in the closed station after t
  is cancelled with all its later sorties, and their targets are reassigned to the drones
  that can still work (from open stations only); every other sortie is kept.
Errors: MC604 (an unknown station), MC602 (a closing time outside the horizon or after the
last landing in the station: nothing to replan), MC601 (no station stays open, or a
redirected landing falls after the horizon).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Collection

import numpy as np

from missionc.diagnostics import DiagnosticSink, did_you_mean
from missionc.ir.events import StationClosed
from missionc.ir.mission import Mission, Vec3
from missionc.ir.plan import DronePlan, Plan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied, candidates, final_sortie, leg_seconds, with_homes
from missionc.replan.state import ceil_period, fleet_state, position_at
from missionc.trajectory.windows import flare_periods, landing_spot

SLACK_PERIODS = 4
"""Periods added to a redirected landing (the estimate is from rest to rest)."""


def without_stations(mission: Mission, closed: Collection[str]) -> Mission:
    """The mission with the `closed` stations removed; a drone that starts or ends its day in
    one of them is given the nearest open station instead (distance between centres, ties
    by name). `mission` itself when nothing is closed."""
    if not closed:
        return mission
    gone = set(closed)
    stations = tuple(s for s in mission.stations if s.name not in gone)
    if not stations:
        return dataclasses.replace(mission, stations=stations)

    def nearest(name: str) -> str:
        c = np.asarray(mission.station(name).box.center)
        return min(
            stations,
            key=lambda s: (float(np.linalg.norm(np.asarray(s.box.center) - c)), s.name),
        ).name

    drones = tuple(
        dataclasses.replace(
            d,
            start=nearest(d.start) if d.start in gone else d.start,
            home=nearest(d.home) if d.home in gone else d.home,
        )
        for d in mission.drones
    )
    return dataclasses.replace(mission, stations=stations, drones=drones)


def _redirect(
    mission: Mission, trajectory: Trajectory, s: Sortie, t: float, velocity: Vec3, closed: str
) -> Sortie | None:
    """`s` (in flight at t with `velocity`, landing in `closed`) landing in the open station
    it reaches first after its last install; None when no station is open."""
    timing = mission.timing
    drone = mission.drone(s.drone)
    t_pin = math.floor(t / timing.period + 1e-9) * timing.period
    if s.visits and s.visits[-1].end > t:
        start_time = s.visits[-1].end
        origin = mission.target(s.visits[-1].target).box.center
        stop = 0.0
    else:
        start_time = t_pin
        traj = trajectory.drone(s.drone)
        origin = position_at(traj, timing.period, timing.sample_period, t_pin)
        stop = max(abs(v) / a for v, a in zip(velocity, drone.a_max, strict=True))
    flare = flare_periods(mission, drone) * timing.period
    best: tuple[float, str] | None = None
    for st in mission.stations:
        if st.name == closed:
            continue
        spot = landing_spot(mission, drone, st.name)
        secs = leg_seconds(mission, s.drone, origin, spot)
        land = ceil_period(start_time + secs + 2 * stop + flare, timing.period) + (
            SLACK_PERIODS * timing.period
        )
        if best is None or (land, st.name) < best:
            best = (land, st.name)
    if best is None:
        return None
    land, name = best
    return dataclasses.replace(s, end_station=name, land=land, refill_end=land)


def close_station(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    event: StationClosed,
    reserve_delay: float,
) -> Applied:
    """The closure applied to the plan (see the module docstring)."""
    sink = DiagnosticSink()
    names = [s.name for s in mission.stations]
    c, t = event.station, event.time
    if c not in names:
        sink.error(
            "MC604",
            f"event `{event.name}`: the mission has no station `{c}`",
            event.span,
            hint=did_you_mean(str(c), names) or f"stations: {', '.join(names)}",
        )
        sink.check()
    uses = [
        s.land if s.end_station == c else s.takeoff
        for p in plan.drones
        for s in p.sorties
        if c in (s.start_station, s.end_station)
    ]
    if not 0 <= t <= mission.timing.horizon or not any(u > t for u in uses):
        sink.error(
            "MC602",
            f"event `{event.name}`: station `{c}` closes at {t:g} s, but "
            + (
                "that is outside the horizon"
                if not 0 <= t <= mission.timing.horizon
                else "no sortie takes off from it or lands in it after that"
            )
            + "; nothing to replan",
            event.span,
            hint="give a time before the station's last use",
        )
        sink.check()
    if len(names) < 2:
        sink.error(
            "MC601",
            f"event `{event.name}`: station `{c}` is the mission's only station; no drone can "
            "land or refill after it closes",
            event.span,
            hint="add a station",
        )
        sink.check()
    states = fleet_state(mission, plan, trajectory, t)
    kept: list[DronePlan] = []
    left: list[tuple[str, str]] = []
    cancelled: list[tuple[str, int]] = []
    retimed: list[tuple[str, int, float, float]] = []
    homes: dict[str, str] = {}
    horizon = mission.timing.horizon
    for dp in plan.drones:
        out: list[Sortie] = []
        for s in dp.sorties:
            if s.land <= t:
                out.append(s)
            elif s.takeoff < t:
                if s.end_station != c:
                    out.append(s)
                    continue
                new = _redirect(mission, trajectory, s, t, states[s.drone].velocity, c)
                assert new is not None  # another station exists
                if new.land > horizon + 1e-9:
                    sink.error(
                        "MC601",
                        f"event `{event.name}`: drone `{s.drone}`, in flight when `{c}` "
                        f"closes, reaches another station only at {new.land:g} s, after the "
                        f"horizon of {horizon:g} s",
                        event.span,
                        hint="raise timing.horizon or place a station nearer the line",
                    )
                    sink.check()
                retimed.append((s.drone, s.index, s.land, new.land))
                out.append(new)
            elif c in (s.start_station, s.end_station):
                break
            else:
                out.append(s)
        dropped = dp.sorties[len(out) :]
        if dropped and out:
            out[-1] = final_sortie(out[-1])
        for s in dropped:
            cancelled.append((dp.drone, s.index))
            left += [(v.target, dp.drone) for v in s.visits]
        end = out[-1].end_station if out else dp.start_station
        if dropped or end != dp.final_station:
            homes[dp.drone] = end
        kept.append(DronePlan(dp.drone, dp.start_station, end, tuple(out)))
    order = {q.name: i for i, q in enumerate(mission.targets)}
    left.sort(key=lambda x: order[x[0]])
    plans = tuple(kept)
    return Applied(
        event,
        t,
        with_homes(mission, homes),
        plans,
        tuple(q for q, _ in left),
        tuple(left),
        candidates(mission, plans, trajectory, None, t, reserve_delay, closed=(c,)),
        None,
        tuple(states[d.name] for d in mission.drones),
        tuple(cancelled),
        tuple(retimed),
        (c,),
    )
