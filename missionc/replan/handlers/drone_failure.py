"""`drone_failure` applied to a built plan.

Input: Mission, Plan, Trajectory and a DroneFailure. Output: an `Applied`: the drone keeps
what it flew; its flight in progress ends with no more installs at its sortie's end station
(`land_at_station`) or straight down at a landing site of its own (`land_here`, see
`replan.landing_site`), landing when it can get there; its later sorties are cancelled; the
targets it did not install are left over; its home becomes the station it ends in.
Errors: MC604 (no such drone), MC602 (no sortie left at that time, or outside the horizon),
MC601 (it cannot land within the horizon).
"""

from __future__ import annotations

import dataclasses

from missionc.diagnostics import DiagnosticSink
from missionc.ir.events import DroneFailure, FailureMode
from missionc.ir.mission import Mission, Vec3
from missionc.ir.plan import DronePlan, Plan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied, candidates, final_sortie, leg_seconds, with_homes
from missionc.replan.fleet_state import DroneState, fleet_state, position_at
from missionc.replan.handler import Handler
from missionc.replan.landing_site import landing_site
from missionc.vehicle.clock import ceil_to_period, floor_to_period
from missionc.vehicle.takeoff_landing import climb_periods, flare_periods, landing_spot

SLACK_PERIODS = 4
"""Periods added to a landing in flight (the leg estimate is from rest to rest)."""


def _check(mission: Mission, plan: Plan, e: DroneFailure, sink: DiagnosticSink) -> None:
    """MC604 for an unknown drone, MC602 when it has nothing left to fly at the time."""
    if e.drone not in {d.name for d in mission.drones}:
        sink.error("MC604", f"event `{e.name}`: the mission has no drone `{e.drone}`", e.span)
        sink.check()
    t = e.time
    planned = {p.drone for p in plan.drones}
    sorties = plan.drone_plan(e.drone).sorties if e.drone in planned else ()
    if not sorties or t >= sorties[-1].land or not 0 <= t <= mission.timing.horizon:
        why = (
            "has no sortie in the plan"
            if not sorties
            else f"has finished its plan at {sorties[-1].land:g} s"
            if t >= sorties[-1].land
            else "is outside the horizon"
        )
        sink.error(
            "MC602",
            f"event `{e.name}`: drone `{e.drone}` fails at {t:g} s but {why}; nothing to replan",
            e.span,
            hint="give a time before the drone's last landing",
        )
        sink.check()


def _landing_time(
    mission: Mission, e: DroneFailure, st: DroneState, flying: Sortie, here: Vec3, spot: Vec3
) -> float:
    """When the drone, failing in `flying`, stands at `spot` after stopping where it is, the
    leg there, the vertical landing flare (and a take-off climb in progress) at firmware
    speeds, and `SLACK_PERIODS`."""
    timing, drone = mission.timing, mission.drone(e.drone)
    t_pin = floor_to_period(e.time, timing.period)
    secs = leg_seconds(mission, e.drone, here, spot)
    stop = max(abs(v) / a for v, a in zip(st.velocity, drone.a_max, strict=True))
    climb = climb_periods(mission, drone)
    climbing = e.time < flying.takeoff + (climb + 1) * timing.period
    vertical = (flare_periods(mission, drone) + (climb if climbing else 0)) * timing.period
    land = ceil_to_period(t_pin + secs + 2 * stop + vertical, timing.period)
    land += SLACK_PERIODS * timing.period
    return max(land, ceil_to_period(e.time, timing.period))


def _land_in_flight(
    mission: Mission, traj: Trajectory, e: DroneFailure, st: DroneState, flying: Sortie
) -> tuple[Mission, Sortie]:
    """The sortie in flight cut at the failure (no more installs, landing where its mode
    says), and the mission with its landing site for `land_here`."""
    timing = mission.timing
    done = tuple(v for v in flying.visits if v.end <= e.time)
    t_pin = floor_to_period(e.time, timing.period)
    here = position_at(traj.drone(e.drone), timing.period, timing.sample_period, t_pin)
    after = mission
    if e.mode is FailureMode.LAND_HERE:
        site = landing_site(mission, e.drone, here)
        after = dataclasses.replace(mission, stations=(*mission.stations, site))
        end, spot = site.name, site.box.center
    else:
        end = flying.end_station
        spot = landing_spot(mission, mission.drone(e.drone), end)
    if e.mode is FailureMode.LAND_AT_STATION and len(done) == len(flying.visits):
        land = flying.land  # already on its way home: nothing changes in this sortie
    else:
        land = _landing_time(mission, e, st, flying, here, spot)
    return after, dataclasses.replace(
        flying, end_station=end, visits=done, land=land, refill_end=land
    )


def _cut(
    mission: Mission, plan: Plan, traj: Trajectory, e: DroneFailure, st: DroneState
) -> tuple[Mission, DronePlan, list[tuple[str, int]], list[tuple[str, int, float, float]]]:
    """The failed drone's plan cut at the failure, the mission after it (its new home, a
    landing site), its cancelled and retimed sorties."""
    t = e.time
    dp = plan.drone_plan(e.drone)
    kept: list[Sortie] = [s for s in dp.sorties if s.land <= t]
    cancelled = [(e.drone, s.index) for s in dp.sorties if s.takeoff >= t]
    retimed: list[tuple[str, int, float, float]] = []
    flying = next((s for s in dp.sorties if s.takeoff < t < s.land), None)
    new_mission = mission
    if flying is not None:
        new_mission, cut = _land_in_flight(mission, traj, e, st, flying)
        if (cut.land, cut.visits, cut.end_station) != (
            flying.land,
            flying.visits,
            flying.end_station,
        ):
            retimed.append((e.drone, flying.index, flying.land, cut.land))
        kept.append(cut)
    if kept:
        kept[-1] = final_sortie(kept[-1])
    final = kept[-1].end_station if kept else mission.drone(e.drone).start
    new_mission = with_homes(new_mission, {e.drone: final})
    return new_mission, DronePlan(e.drone, dp.start_station, final, tuple(kept)), cancelled, retimed


def apply(
    mission: Mission, plan: Plan, trajectory: Trajectory, e: DroneFailure, reserve_delay: float
) -> Applied:
    """The failure applied to the plan (see the module docstring)."""
    sink = DiagnosticSink()
    _check(mission, plan, e, sink)
    states = fleet_state(mission, plan, trajectory, e.time)
    new_mission, cut, cancelled, retimed = _cut(mission, plan, trajectory, e, states[e.drone])
    horizon = mission.timing.horizon
    if cut.sorties and cut.sorties[-1].land > horizon + 1e-9:
        sink.error(
            "MC601",
            f"event `{e.name}`: drone `{e.drone}`, failing in flight at {e.time:g} s, needs "
            f"until {cut.sorties[-1].land:g} s to land ({e.mode.value}), after the horizon "
            f"of {horizon:g} s",
            e.span,
            hint="raise timing.horizon so that a drone failing late can still land in it",
        )
        sink.check()
    done = {v.target for s in cut.sorties for v in s.visits}
    left = tuple(
        v.target for s in plan.drone_plan(e.drone).sorties for v in s.visits if v.target not in done
    )
    kept = tuple(cut if p.drone == e.drone else p for p in plan.drones)
    return Applied(
        event=e,
        time=e.time,
        mission=new_mission,
        kept=kept,
        targets=left,
        origin=tuple((q, e.drone) for q in left),
        candidates=candidates(mission, kept, trajectory, e.drone, e.time, reserve_delay),
        failed=e.drone,
        states=tuple(states[d.name] for d in mission.drones),
        cancelled=tuple(cancelled),
        retimed=tuple(retimed),
        rewritten=e.drone,
    )


HANDLER = Handler(apply)
