"""The wider reassignment, when the left-over targets do not fit after the other drones'
plans: every sortie not yet started is pooled too.

Input: Mission, Trajectory and an `Applied`. Output: the `Applied` with those sorties
cancelled and their targets added to the ones to reassign.
"""

from __future__ import annotations

import dataclasses

from missionc.ir.mission import Mission
from missionc.ir.plan import DronePlan
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied, candidates, final_sortie


def _cut_at(dp: DronePlan, t: float) -> DronePlan:
    """`dp` without its sorties that take off at or after t; it ends where the last kept
    one lands."""
    keep = [s for s in dp.sorties if s.takeoff < t]
    if keep:
        keep[-1] = final_sortie(keep[-1])
    final = keep[-1].end_station if keep else dp.start_station
    return DronePlan(dp.drone, dp.start_station, final, tuple(keep))


def repool(
    mission: Mission, trajectory: Trajectory, applied: Applied, reserve_delay: float
) -> Applied:
    """A wider change: also cancel every sortie that takes off at or after the event (of all
    drones but `applied.rewritten`, the failed or delayed one) and pool its targets with the
    left-over ones; a drone left without a new sortie ends where its last kept sortie lands.
    `applied` itself when there is no such sortie."""
    t, fixed = applied.time, applied.rewritten
    kept: list[DronePlan] = []
    extra: list[tuple[str, str]] = []
    cancelled = list(applied.cancelled)
    for dp in applied.kept:
        drop = [s for s in dp.sorties if s.takeoff >= t]
        if dp.drone == fixed or not drop:
            kept.append(dp)
            continue
        kept.append(_cut_at(dp, t))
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
