"""`drone_delay` applied to a built plan.

Input: Mission, Plan, Trajectory and a DroneDelay. Output: an `Applied`: the drone's plan
from t on is late by the delay (rounded up to the period; a hold in progress lasts that much
longer); the sorties that would then land after the horizon are cancelled and their targets
left over for the other drones; the drone ends its day where its last kept sortie lands.
Errors: MC604 (no such drone), MC602 (no sortie left at that time), MC601 (the sortie in
flight would land after the horizon).
"""

from __future__ import annotations

import dataclasses

from missionc.diagnostics import DiagnosticSink
from missionc.ir.events import DroneDelay
from missionc.ir.mission import Mission
from missionc.ir.plan import DronePlan, Plan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied, candidates, final_sortie, with_homes
from missionc.replan.fleet_state import fleet_state
from missionc.replan.handler import Handler
from missionc.vehicle.clock import ceil_to_period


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


def _sorties(
    mission: Mission, plan: Plan, e: DroneDelay, sink: DiagnosticSink
) -> tuple[Sortie, ...]:
    """The drone's sorties; MC604 for an unknown drone, MC602 when none is left at t."""
    if e.drone not in {d.name for d in mission.drones}:
        sink.error("MC604", f"event `{e.name}`: the mission has no drone `{e.drone}`", e.span)
        sink.check()
    planned = {p.drone for p in plan.drones}
    sorties = plan.drone_plan(e.drone).sorties if e.drone in planned else ()
    if not sorties or e.time >= sorties[-1].land:
        sink.error(
            "MC602",
            f"event `{e.name}`: drone `{e.drone}` is delayed at {e.time:g} s but has no "
            "sortie left to fly; nothing to replan",
            e.span,
            hint="give a time before the drone's last landing",
        )
        sink.check()
    return sorties


def apply(
    mission: Mission, plan: Plan, trajectory: Trajectory, e: DroneDelay, reserve_delay: float
) -> Applied:
    """The delay applied to the plan (see the module docstring)."""
    sink = DiagnosticSink()
    sorties = _sorties(mission, plan, e, sink)
    t, horizon = e.time, mission.timing.horizon
    dt = ceil_to_period(e.delay, mission.timing.period)
    states = fleet_state(mission, plan, trajectory, t)
    moved = [_shifted(s, t, dt) for s in sorties]
    keep = [s for s in moved if s.land <= horizon + 1e-9]
    drop = [s for s in moved if s.land > horizon + 1e-9]
    if any(s.takeoff < t for s in drop):
        sink.error(
            "MC601",
            f"event `{e.name}`: delayed by {dt:g} s, drone `{e.drone}` would land its "
            f"sortie in flight after the horizon of {horizon:g} s",
            e.span,
            hint="a shorter delay, or treat it as a drone_failure (its targets are reassigned)",
        )
        sink.check()
    retimed = [
        (e.drone, a.index, a.land, b.land) for a, b in zip(sorties, keep, strict=False) if a != b
    ]
    if keep and drop:
        keep[-1] = final_sortie(keep[-1])
    final = keep[-1].end_station if keep else mission.drone(e.drone).start
    cut = DronePlan(e.drone, plan.drone_plan(e.drone).start_station, final, tuple(keep))
    left = tuple(v.target for s in drop for v in s.visits)
    rehomed = final != mission.drone(e.drone).home
    kept = tuple(cut if p.drone == e.drone else p for p in plan.drones)
    return Applied(
        event=e,
        time=t,
        mission=with_homes(mission, {e.drone: final} if rehomed else {}),
        kept=kept,
        targets=left,
        origin=tuple((q, e.drone) for q in left),
        candidates=candidates(mission, kept, trajectory, e.drone, t, reserve_delay),
        failed=None,
        states=tuple(states[d.name] for d in mission.drones),
        cancelled=tuple((e.drone, s.index) for s in drop),
        retimed=tuple(retimed),
        rewritten=e.drone,
    )


HANDLER = Handler(apply)
