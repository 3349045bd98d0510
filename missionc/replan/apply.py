"""Apply an event to a built plan: what stays, what is cut, which targets are left over.

Input: Mission, Plan, Trajectory and an Event. Output: an `Applied`: the mission as it is
after the event (a failed drone's home becomes the station it ends in; LAND_HERE adds a
landing site under the drone as a station of its own), the plan of every drone cut at the
event (a failed drone keeps what it flew; its flight in progress ends at its sortie's end
station with no more installs, or straight down for LAND_HERE), the targets to reassign and
the candidate drones with the time and station they are ready.
Errors: MC602 (the event is after the drone finished, or concerns a drone with no plan),
MC604 (an unknown name), MC601 (a delay that pushes the sortie in flight past the horizon).
A station closing is applied by `replan.closure`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from missionc.diagnostics import DiagnosticSink
from missionc.ir.events import DroneDelay, DroneFailure, Event, FailureMode, InstallFailure
from missionc.ir.mission import Box, Mission, Station, Vec3
from missionc.ir.plan import DronePlan, Plan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import (
    Applied,
    candidates,
    final_sortie,
    leg_seconds,
    with_homes,
)
from missionc.replan.closure import close_station
from missionc.replan.state import DroneState, ceil_period, fleet_state, position_at
from missionc.trajectory.windows import (
    autopilot_margin,
    climb_periods,
    flare_periods,
    landing_spot,
)

LANDING_SITE_HALF = 0.5
"""Half width (m) of the landing site box of a LAND_HERE failure."""
SITE_STEP = 0.5
SITE_RINGS = 120
"""A LAND_HERE site is searched on rings SITE_STEP apart, up to SITE_RINGS · SITE_STEP m."""
SITE_MARGIN = 0.5
"""m kept between a site's descent column and an obstacle, beyond ε and the path tolerance."""


def _site(mission: Mission, drone: str, p: Vec3) -> Station:
    """A landing site (a station of its own) on the ground as near under `p` as it can be:
    the nearest point (rings of `SITE_STEP`, 16 bearings) inside the workspace whose column
    from the ground to above `p` clears every obstacle (a drone above the wire must not
    descend onto it), and every pad and landing spot of the other drones by the planned
    separation. Straight under
    `p` when nothing is in the way, clamped to the workspace when nothing is clear."""
    ws, h = mission.workspace, LANDING_SITE_HALF
    gap = mission.safety.epsilon + autopilot_margin(mission) + SITE_MARGIN
    gamma = mission.safety.separation + 2 * autopilot_margin(mission)
    lo = np.asarray([o.box.lo for o in mission.obstacles], dtype=np.float64).reshape(-1, 3)
    hi = np.asarray([o.box.hi for o in mission.obstacles], dtype=np.float64).reshape(-1, 3)
    ground = [d.pad[:2] for d in mission.drones if d.name != drone]  # where others stand
    ground += [
        landing_spot(mission, d, st.name)[:2]
        for d in mission.drones
        for st in mission.stations
        if d.name != drone and st.name != d.start
    ]
    pads = np.asarray(ground, dtype=np.float64).reshape(-1, 2)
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


def _cut_failed(
    mission: Mission, plan: Plan, traj: Trajectory, e: DroneFailure, st: DroneState
) -> tuple[Mission, DronePlan, list[tuple[str, int]], list[tuple[str, int, float, float]]]:
    t = e.time
    timing = mission.timing
    dp = plan.drone_plan(st.drone)
    kept: list[Sortie] = [s for s in dp.sorties if s.land <= t]
    cancelled = [(st.drone, s.index) for s in dp.sorties if s.takeoff >= t]
    retimed: list[tuple[str, int, float, float]] = []
    flying = next((s for s in dp.sorties if s.takeoff < t < s.land), None)
    new_mission = mission
    if flying is not None:
        done = tuple(v for v in flying.visits if v.end <= t)
        t_pin = math.floor(t / timing.period + 1e-9) * timing.period
        here = position_at(traj.drone(st.drone), timing.period, timing.sample_period, t_pin)
        if e.mode is FailureMode.LAND_HERE:
            site = _site(mission, st.drone, here)
            new_mission = dataclasses.replace(mission, stations=(*mission.stations, site))
            end, spot = site.name, site.box.center
        else:
            end = flying.end_station
            spot = landing_spot(mission, mission.drone(st.drone), end)
        if e.mode is FailureMode.LAND_AT_STATION and len(done) == len(flying.visits):
            land = flying.land  # already on its way home: nothing changes in this sortie
        else:
            secs = leg_seconds(mission, st.drone, here, spot)
            # time to stop first (the leg time is from rest), and four periods of slack
            a_max = mission.drone(st.drone).a_max
            stop = max(abs(v) / a for v, a in zip(st.velocity, a_max, strict=True))
            # the vertical landing flare (and a take-off climb in progress) at firmware speeds
            drone = mission.drone(st.drone)
            climb = climb_periods(mission, drone)
            climbing = t < flying.takeoff + (climb + 1) * timing.period
            vertical = (flare_periods(mission, drone) + (climb if climbing else 0)) * (
                timing.period
            )
            land = ceil_period(t_pin + secs + 2 * stop + vertical, timing.period) + 4 * (
                timing.period
            )
            land = max(land, ceil_period(t, timing.period))
        cut = dataclasses.replace(flying, end_station=end, visits=done, land=land, refill_end=land)
        if land != flying.land or len(done) != len(flying.visits) or end != flying.end_station:
            retimed.append((st.drone, flying.index, flying.land, land))
        kept.append(cut)
    if kept:
        kept[-1] = final_sortie(kept[-1])
    final = kept[-1].end_station if kept else mission.drone(st.drone).start
    new_mission = with_homes(new_mission, {st.drone: final})
    return (
        new_mission,
        DronePlan(st.drone, dp.start_station, final, tuple(kept)),
        cancelled,
        retimed,
    )


def repool(
    mission: Mission, trajectory: Trajectory, applied: Applied, reserve_delay: float
) -> Applied:
    """A wider change: also cancel every sortie that takes off at or after the event (of all
    drones but the failed or delayed one) and pool its targets with the left-over ones; a
    drone left without a new sortie ends where its last kept sortie lands. `applied` itself
    when there is no such sortie."""
    t = applied.time
    fixed = applied.failed or (
        applied.event.drone if isinstance(applied.event, DroneDelay) else None
    )
    kept: list[DronePlan] = []
    extra: list[tuple[str, str]] = []
    cancelled = list(applied.cancelled)
    for dp in applied.kept:
        drop = [s for s in dp.sorties if s.takeoff >= t]
        if dp.drone == fixed or not drop:
            kept.append(dp)
            continue
        keep = [s for s in dp.sorties if s.takeoff < t]
        if keep:
            keep[-1] = final_sortie(keep[-1])
        final = keep[-1].end_station if keep else dp.start_station
        kept.append(DronePlan(dp.drone, dp.start_station, final, tuple(keep)))
        for s in drop:
            cancelled.append((dp.drone, s.index))
            extra += [(v.target, dp.drone) for v in s.visits]
    if not extra:
        return applied
    pooled = {q for q, _ in applied.origin} | {q for q, _ in extra}
    origin = dict(applied.origin) | dict(extra)
    order = [q.name for q in mission.targets if q.name in pooled]
    return dataclasses.replace(
        applied,
        kept=tuple(kept),
        targets=tuple(order),
        origin=tuple((q, origin[q]) for q in order),
        candidates=candidates(
            mission, tuple(kept), trajectory, fixed, t, reserve_delay, closed=applied.closed
        ),
        cancelled=tuple(cancelled),
    )


def _shifted(s: Sortie, t: float, dt: float) -> Sortie:
    """Every time of `s` at or after t moved by dt (a hold in progress lasts dt longer)."""

    def mv(x: float) -> float:
        return x + dt if x >= t else x

    return dataclasses.replace(
        s,
        takeoff=mv(s.takeoff),
        land=mv(s.land),
        refill_end=mv(s.refill_end),
        visits=tuple(dataclasses.replace(v, start=mv(v.start), end=mv(v.end)) for v in s.visits),
    )


def _delay(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    event: DroneDelay,
    reserve_delay: float,
    sink: DiagnosticSink,
) -> Applied:
    """DRONE_DELAY: the drone's plan from t on is late by the delay (rounded up to T); the
    sorties that would then land after the horizon are cancelled and their targets
    reassigned to the other drones (the drone ends where its last kept sortie lands)."""
    names = {p.drone for p in plan.drones}
    if event.drone not in {d.name for d in mission.drones}:
        sink.error("MC604", f"event `{event.name}`: the mission has no drone `{event.drone}`")
        sink.check()
    t, period = event.time, mission.timing.period
    sorties = plan.drone_plan(event.drone).sorties if event.drone in names else ()
    if not sorties or t >= sorties[-1].land:
        sink.error(
            "MC602",
            f"event `{event.name}`: drone `{event.drone}` is delayed at {t:g} s but has no "
            "sortie left to fly; nothing to replan",
            event.span,
            hint="give a time before the drone's last landing",
        )
        sink.check()
    dt = ceil_period(event.delay, period)
    states = fleet_state(mission, plan, trajectory, t)
    moved = [_shifted(s, t, dt) for s in sorties]
    horizon = mission.timing.horizon
    keep = [s for s in moved if s.land <= horizon + 1e-9]
    drop = [s for s in moved if s.land > horizon + 1e-9]
    if any(s.takeoff < t for s in drop):
        sink.error(
            "MC601",
            f"event `{event.name}`: delayed by {dt:g} s, drone `{event.drone}` would land its "
            f"sortie in flight after the horizon of {horizon:g} s",
            event.span,
            hint="a shorter delay, or treat it as a drone_failure (its targets are reassigned)",
        )
        sink.check()
    retimed = [
        (event.drone, a.index, a.land, b.land)
        for a, b in zip(sorties, keep, strict=False)
        if a != b
    ]
    if keep:
        keep[-1] = final_sortie(keep[-1]) if drop else keep[-1]
    final = keep[-1].end_station if keep else mission.drone(event.drone).start
    dp = plan.drone_plan(event.drone)
    cut = DronePlan(event.drone, dp.start_station, final, tuple(keep))
    left = tuple(v.target for s in drop for v in s.visits)
    rehomed = final != mission.drone(event.drone).home
    new_mission = with_homes(mission, {event.drone: final} if rehomed else {})
    kept = tuple(cut if p.drone == event.drone else p for p in plan.drones)
    cands = candidates(mission, kept, trajectory, event.drone, t, reserve_delay)
    return Applied(
        event,
        t,
        new_mission,
        kept,
        left,
        tuple((q, event.drone) for q in left),
        cands,
        None,
        tuple(states[d.name] for d in mission.drones),
        tuple((event.drone, s.index) for s in drop),
        tuple(retimed),
    )


def apply_event(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    event: Event,
    *,
    reserve_delay: float | None = None,
) -> Applied:
    """The event applied to the plan (see the module docstring). `reserve_delay` (s, default
    T_rs) is how long a drone waiting on the ground takes to launch after the event."""
    sink = DiagnosticSink()
    delay = mission.timing.t_refill if reserve_delay is None else reserve_delay
    names = {d.name for d in mission.drones}
    span = event.span
    if isinstance(event, DroneFailure):
        if event.drone not in names:
            sink.error(
                "MC604", f"event `{event.name}`: the mission has no drone `{event.drone}`", span
            )
            sink.check()
        t = event.time
        states = fleet_state(mission, plan, trajectory, t)
        st = states[event.drone]
        sorties = (
            plan.drone_plan(event.drone).sorties
            if event.drone in {p.drone for p in plan.drones}
            else ()
        )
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
                f"event `{event.name}`: drone `{event.drone}` fails at {t:g} s but {why}; "
                "nothing to replan",
                span,
                hint="give a time before the drone's last landing",
            )
            sink.check()
        new_mission, cut, cancelled, retimed = _cut_failed(mission, plan, trajectory, event, st)
        horizon = mission.timing.horizon
        if cut.sorties and cut.sorties[-1].land > horizon + 1e-9:
            sink.error(
                "MC601",
                f"event `{event.name}`: drone `{event.drone}`, failing in flight at {t:g} s, "
                f"needs until {cut.sorties[-1].land:g} s to land ({event.mode.value}), after "
                f"the horizon of {horizon:g} s",
                span,
                hint="raise timing.horizon so that a drone failing late can still land in it",
            )
            sink.check()
        dp = plan.drone_plan(event.drone)
        done = {v.target for s in cut.sorties for v in s.visits}
        left = tuple(v.target for s in dp.sorties for v in s.visits if v.target not in done)
        kept = tuple(cut if p.drone == event.drone else p for p in plan.drones)
        cands = candidates(mission, kept, trajectory, event.drone, t, delay)
        return Applied(
            event,
            t,
            new_mission,
            kept,
            left,
            tuple((q, event.drone) for q in left),
            cands,
            event.drone,
            tuple(states[d.name] for d in mission.drones),
            tuple(cancelled),
            tuple(retimed),
        )
    if isinstance(event, InstallFailure):
        hit = [(d, i, v) for d, i, v in plan.visits() if v.target == event.target]
        if not hit:
            sink.error("MC604", f"event `{event.name}`: no visit of target `{event.target}`", span)
            sink.check()
        drone, index, visit = hit[0]
        t = visit.end if event.time is None or event.time < visit.end else event.time
        states = fleet_state(mission, plan, trajectory, t)
        kept_plans = []
        for p in plan.drones:
            ss = tuple(
                dataclasses.replace(
                    s, visits=tuple(v for v in s.visits if v.target != event.target)
                )
                if p.drone == drone and s.index == index
                else s
                for s in p.sorties
            )
            kept_plans.append(dataclasses.replace(p, sorties=ss))
        cands = candidates(mission, tuple(kept_plans), trajectory, None, t, delay)
        return Applied(
            event,
            t,
            mission,
            tuple(kept_plans),
            (event.target,),
            ((event.target, drone),),
            cands,
            None,
            tuple(states[d.name] for d in mission.drones),
            (),
            (),
        )
    if isinstance(event, DroneDelay):
        return _delay(mission, plan, trajectory, event, delay, sink)
    return close_station(mission, plan, trajectory, event, delay)
