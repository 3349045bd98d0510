"""`station_closed` applied to a built plan: no take-off from the station, no landing in it
and no refill there after t.

Input: Mission, Plan, Trajectory and a StationClosed. Output: an `Applied` with the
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

from missionc.diagnostics import DiagnosticSink, did_you_mean
from missionc.ir.events import StationClosed
from missionc.ir.mission import Mission, Vec3
from missionc.ir.plan import DronePlan, Plan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied, candidates, final_sortie, leg_seconds, with_homes
from missionc.replan.fleet_state import DroneState, fleet_state, position_at
from missionc.replan.handler import Handler
from missionc.vehicle.clock import ceil_to_period, floor_to_period
from missionc.vehicle.takeoff_landing import flare_periods, landing_spot

SLACK_PERIODS = 4
"""Periods added to a redirected landing (the estimate is from rest to rest)."""


def _redirect(
    mission: Mission, trajectory: Trajectory, s: Sortie, t: float, velocity: Vec3, closed: str
) -> Sortie | None:
    """`s` (in flight at t with `velocity`, landing in `closed`) landing in the open station
    it reaches first after its last install; None when no station is open."""
    timing = mission.timing
    drone = mission.drone(s.drone)
    t_pin = floor_to_period(t, timing.period)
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
        land = ceil_to_period(start_time + secs + 2 * stop + flare, timing.period) + (
            SLACK_PERIODS * timing.period
        )
        if best is None or (land, st.name) < best:
            best = (land, st.name)
    if best is None:
        return None
    land, name = best
    return dataclasses.replace(s, end_station=name, land=land, refill_end=land)


def _check(mission: Mission, plan: Plan, e: StationClosed, sink: DiagnosticSink) -> None:
    """MC604 for an unknown station, MC602 when nothing uses it after the closing time,
    MC601 when it is the only station."""
    names = [s.name for s in mission.stations]
    c, t = e.station, e.time
    if c not in names:
        sink.error(
            "MC604",
            f"event `{e.name}`: the mission has no station `{c}`",
            e.span,
            hint=did_you_mean(c, names) or f"stations: {', '.join(names)}",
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
            f"event `{e.name}`: station `{c}` closes at {t:g} s, but "
            + (
                "that is outside the horizon"
                if not 0 <= t <= mission.timing.horizon
                else "no sortie takes off from it or lands in it after that"
            )
            + "; nothing to replan",
            e.span,
            hint="give a time before the station's last use",
        )
        sink.check()
    if len(names) < 2:
        sink.error(
            "MC601",
            f"event `{e.name}`: station `{c}` is the mission's only station; no drone can "
            "land or refill after it closes",
            e.span,
            hint="add a station",
        )
        sink.check()


def _kept(
    mission: Mission,
    trajectory: Trajectory,
    e: StationClosed,
    dp: DronePlan,
    states: dict[str, DroneState],
    sink: DiagnosticSink,
) -> list[Sortie]:
    """The sorties of `dp` the closure keeps: those before it, those in flight (redirected
    when they were to land in the station; MC601 when that lands after the horizon), and
    those after it up to the first that would use the station."""
    c, t, horizon = e.station, e.time, mission.timing.horizon
    out: list[Sortie] = []
    for s in dp.sorties:
        if s.land <= t or (s.takeoff < t and s.end_station != c):
            out.append(s)
        elif s.takeoff < t:
            new = _redirect(mission, trajectory, s, t, states[s.drone].velocity, c)
            assert new is not None  # another station exists
            if new.land > horizon + 1e-9:
                sink.error(
                    "MC601",
                    f"event `{e.name}`: drone `{s.drone}`, in flight when `{c}` closes, "
                    f"reaches another station only at {new.land:g} s, after the horizon of "
                    f"{horizon:g} s",
                    e.span,
                    hint="raise timing.horizon or place a station nearer the line",
                )
                sink.check()
            out.append(new)
        elif c in (s.start_station, s.end_station):
            break
        else:
            out.append(s)
    return out


def apply(
    mission: Mission, plan: Plan, trajectory: Trajectory, e: StationClosed, reserve_delay: float
) -> Applied:
    """The closure applied to the plan (see the module docstring)."""
    sink = DiagnosticSink()
    _check(mission, plan, e, sink)
    states = fleet_state(mission, plan, trajectory, e.time)
    kept: list[DronePlan] = []
    left: list[tuple[str, str]] = []
    cancelled: list[tuple[str, int]] = []
    retimed: list[tuple[str, int, float, float]] = []
    homes: dict[str, str] = {}
    for dp in plan.drones:
        out = _kept(mission, trajectory, e, dp, states, sink)
        retimed += [
            (dp.drone, a.index, a.land, b.land)
            for a, b in zip(dp.sorties, out, strict=False)
            if a != b
        ]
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
        event=e,
        time=e.time,
        mission=with_homes(mission, homes),
        kept=plans,
        targets=tuple(q for q, _ in left),
        origin=tuple(left),
        candidates=candidates(
            mission, plans, trajectory, None, e.time, reserve_delay, closed=(e.station,)
        ),
        failed=None,
        states=tuple(states[d.name] for d in mission.drones),
        cancelled=tuple(cancelled),
        retimed=tuple(retimed),
        closed=(e.station,),
    )


HANDLER = Handler(apply)
