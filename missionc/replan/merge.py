"""Merging a reassignment into the plans an event kept: the plan and the mission of the
replanned build.

Input: the mission after the event, its `Applied`, the `Reassignment` of the left-over
targets and the plan of the build. Output: `merge` → the Plan over the whole horizon (the
kept sorties, then the new ones); `replanned_mission` → the Mission of the replanned build.
"""

from __future__ import annotations

import dataclasses

from missionc.ir.mission import Mission, ObjectiveKind
from missionc.ir.plan import DronePlan, Plan, Sortie
from missionc.replan.applied import Applied
from missionc.replan.reassign import Reassignment
from missionc.vehicle.clock import ceil_to_period


def _with_new_sorties(dp: DronePlan, extra: tuple[Sortie, ...], refill: float) -> DronePlan:
    """`dp` with `extra` appended (indices continued, its last sortie given its refill)."""
    sorties: list[Sortie] = list(dp.sorties)
    if not extra:
        final = sorties[-1].end_station if sorties else dp.final_station
        return DronePlan(dp.drone, dp.start_station, final, tuple(sorties))
    if sorties:
        last = sorties[-1]
        sorties[-1] = dataclasses.replace(last, refill_end=last.land + refill)
    base_index = len(sorties)
    sorties += [dataclasses.replace(s, index=base_index + i) for i, s in enumerate(extra)]
    return DronePlan(dp.drone, dp.start_station, extra[-1].end_station, tuple(sorties))


def merge(mission: Mission, applied: Applied, new: Reassignment, base: Plan) -> Plan:
    """The kept plans with the new sorties appended (indices continued, the previous last
    sortie given its refill), as a Plan over the whole horizon."""
    timing = mission.timing
    refill = ceil_to_period(timing.t_refill, timing.period)
    plans = [_with_new_sorties(dp, new.of(dp.drone), refill) for dp in applied.kept]
    order = {d.name: i for i, d in enumerate(mission.drones)}
    plans.sort(key=lambda p: order.get(p.drone, len(order)))
    makespan = max((p.finish for p in plans), default=0.0)
    total = float(sum(p.length for p in plans))
    kept_finish = max((p.finish for p in applied.kept), default=0.0)
    objective = makespan if mission.objective.kind is ObjectiveKind.MAKESPAN else total
    bound = kept_finish if mission.objective.kind is ObjectiveKind.MAKESPAN else 0.0
    bound = min(bound, objective)
    return Plan(
        mission=mission.name,
        objective_kind=mission.objective.kind,
        objective=objective,
        bound=bound,
        gap=max(0.0, (objective - bound) / max(abs(objective), 1e-9)),
        status=base.status,
        drones=tuple(plans),
        total_distance=total,
        makespan=makespan,
    )


def replanned_mission(applied: Applied, plan: Plan) -> Mission:
    """The mission of the build replanned after `applied.event` with `plan` (its Plan over
    the whole horizon): the mission as the event leaves it (a LAND_HERE landing site, a
    failed drone's new home), and every drone whose `plan` now ends at another station than
    its home ending its day there. `replan` and the reading of a replanned build folder both
    use it, so the two give the same Mission."""
    mission = applied.mission
    ends = {p.drone: p.sorties[-1].end_station for p in plan.drones if p.sorties}
    drones = tuple(
        dataclasses.replace(d, home=ends[d.name])
        if d.name in ends and mission.home_box(d) != mission.station(ends[d.name]).box
        else d
        for d in mission.drones
    )
    return dataclasses.replace(mission, drones=drones)
