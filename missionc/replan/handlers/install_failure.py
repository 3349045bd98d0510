"""`install_failure` applied to a built plan.

Input: Mission, Plan, Trajectory and an InstallFailure. Output: an `Applied` at the end of
the target's hold (or the event's time, if later): the visit is taken out of its sortie
(the drone flies on with its plan) and the target is left over, for any drone.
Errors: MC604 (no sortie of the plan visits the target).
"""

from __future__ import annotations

import dataclasses

from missionc.diagnostics import DiagnosticSink
from missionc.ir.events import InstallFailure
from missionc.ir.mission import Mission
from missionc.ir.plan import DronePlan, Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied, candidates
from missionc.replan.fleet_state import fleet_state
from missionc.replan.handler import Handler


def _without_visit(p: DronePlan, index: int, target: str) -> DronePlan:
    """`p` with the visit of `target` taken out of its sortie `index`."""
    sorties = tuple(
        dataclasses.replace(s, visits=tuple(v for v in s.visits if v.target != target))
        if s.index == index
        else s
        for s in p.sorties
    )
    return dataclasses.replace(p, sorties=sorties)


def apply(
    mission: Mission, plan: Plan, trajectory: Trajectory, e: InstallFailure, reserve_delay: float
) -> Applied:
    """The failed installation applied to the plan (see the module docstring)."""
    hit = [(d, i, v) for d, i, v in plan.visits() if v.target == e.target]
    if not hit:
        sink = DiagnosticSink()
        sink.error("MC604", f"event `{e.name}`: no visit of target `{e.target}`", e.span)
        sink.check()
    drone, index, visit = hit[0]
    t = visit.end if e.time is None or e.time < visit.end else e.time
    states = fleet_state(mission, plan, trajectory, t)
    kept = tuple(_without_visit(p, index, e.target) if p.drone == drone else p for p in plan.drones)
    return Applied(
        event=e,
        time=t,
        mission=mission,
        kept=kept,
        targets=(e.target,),
        origin=((e.target, drone),),
        candidates=candidates(mission, kept, trajectory, None, t, reserve_delay),
        failed=None,
        states=tuple(states[d.name] for d in mission.drones),
        cancelled=(),
        retimed=(),
    )


def when(e: InstallFailure, plan: Plan) -> float | None:
    """Its time, or without one the end of the target's hold (None when no sortie visits
    it)."""
    if e.time is not None:
        return e.time
    ends = [v.end for _, _, v in plan.visits() if v.target == e.target]
    return ends[0] if ends else None


HANDLER = Handler(apply, when=when)
