"""Reassign the targets left by an event to the drones still available.

Input: the Mission, the names of the targets to place and the candidate drones, each with the
station and pad it takes off from and the time it is ready (a multiple of T). Output: a
`Reassignment`: new sorties per drone on the mission clock, or the largest share of the
targets that fits (MC601 is reported by the caller).

Method: the assignment stage (`missionc.assign.assign`) runs on a sub-mission of the
remaining targets in which every candidate is an active drone starting at rest at its pad.
The assignment has no per-drone ready time, so the candidates are taken in order of ready
time and, for each k, the first k of them solve the sub-mission with the horizon
T_N − (ready time of the k-th); each drone's sorties are then shifted by its own ready time
(so every sortie fits the horizon). Adding a drone that is ready earlier never hurts at a
given horizon, so these k prefixes are the only candidate sets to try; the plan that finishes
first wins (ties: fewer drones). This is conservative: a drone ready early is planned as if
the horizon were that of the latest drone of its set.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

from missionc.diagnostics import MissionError
from missionc.ir.mission import DroneRole, Mission, Vec3
from missionc.ir.plan import Plan, Sortie, Visit


@dataclass(frozen=True, slots=True)
class Candidate:
    """A drone that can take more work: from `station` (standing at `pad`) at `ready`."""

    drone: str
    station: str
    pad: Vec3
    ready: float


@dataclass(frozen=True, slots=True)
class Reassignment:
    """New sorties (mission clock, indices from 0) per drone, the targets they install, the
    targets that could not be placed, the time the last new sortie lands, and the number of
    assignment solves it took."""

    sorties: tuple[tuple[str, tuple[Sortie, ...]], ...]
    placed: tuple[str, ...]
    unplaced: tuple[str, ...]
    finish: float
    solves: int

    @property
    def complete(self) -> bool:
        return not self.unplaced

    def of(self, drone: str) -> tuple[Sortie, ...]:
        for name, ss in self.sorties:
            if name == drone:
                return ss
        return ()


def sub_mission(
    mission: Mission, targets: Sequence[str], candidates: Sequence[Candidate], horizon: float
) -> Mission:
    """The mission of the remaining targets flown by the candidates from rest at time 0."""
    keep = set(targets)
    drones = tuple(
        dataclasses.replace(
            mission.drone(c.drone), start=c.station, pad=c.pad, role=DroneRole.ACTIVE
        )
        for c in candidates
    )
    return dataclasses.replace(
        mission,
        name=f"{mission.name}-replan",
        targets=tuple(t for t in mission.targets if t.name in keep),
        drones=drones,
        timing=dataclasses.replace(mission.timing, horizon=horizon),
        requirements=(),
        events=(),
    )


def _shift(s: Sortie, dt: float) -> Sortie:
    return dataclasses.replace(
        s,
        takeoff=s.takeoff + dt,
        land=s.land + dt,
        refill_end=s.refill_end + dt,
        visits=tuple(Visit(v.target, v.start + dt, v.end + dt) for v in s.visits),
    )


def _try(
    mission: Mission,
    targets: Sequence[str],
    chosen: Sequence[Candidate],
    time_limit: float,
) -> tuple[tuple[tuple[str, tuple[Sortie, ...]], ...], float] | None:
    """Sorties per drone (shifted) and the finish, or None when the sub-mission has no plan."""
    from missionc.assign import assign

    horizon = mission.timing.horizon - max(c.ready for c in chosen)
    if horizon <= 0:
        return None
    sub = sub_mission(mission, targets, chosen, horizon)
    try:
        plan: Plan = assign(sub, time_limit=time_limit)
    except MissionError:
        return None
    out = []
    finish = 0.0
    for c in chosen:
        ss = tuple(_shift(s, c.ready) for s in plan.drone_plan(c.drone).sorties)
        if ss:
            finish = max(finish, ss[-1].land)
            if ss[-1].land > mission.timing.horizon + 1e-9:
                return None
        out.append((c.drone, ss))
    return tuple(out), finish


def reassign(
    mission: Mission,
    targets: Sequence[str],
    candidates: Sequence[Candidate],
    *,
    time_limit: float = 10.0,
    partial: bool = True,
    first_fit: bool = False,
) -> Reassignment:
    """Place `targets` on the candidates (see the module docstring). When no candidate set
    places them all and `partial`, the largest leading share (line order) that fits is
    returned with the rest in `unplaced`. With `first_fit`, the first candidate set (in ready
    order) that places them all is taken, not the one that finishes first (fewer solves)."""
    order = sorted(candidates, key=lambda c: (c.ready, c.drone))
    ordered_targets = [t.name for t in mission.targets if t.name in set(targets)]
    if not ordered_targets:
        return Reassignment((), (), (), 0.0, 0)
    solves = 0
    best: tuple[tuple[tuple[str, tuple[Sortie, ...]], ...], float] | None = None
    for k in range(1, len(order) + 1):
        if k < len(order) and order[k].ready == order[k - 1].ready:
            continue  # the next prefix has the same horizon and one drone more
        solves += 1
        got = _try(mission, ordered_targets, order[:k], time_limit)
        if got is not None and (best is None or got[1] < best[1] - 1e-9):
            best = got
            if first_fit:
                break
    if best is not None:
        return Reassignment(best[0], tuple(ordered_targets), (), best[1], solves)
    if not partial or not order:
        return Reassignment((), (), tuple(ordered_targets), 0.0, solves)
    lo, hi = 0, len(ordered_targets)  # lo: a count known to fit (0 always does)
    found: tuple[tuple[tuple[str, tuple[Sortie, ...]], ...], float] = ((), 0.0)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        solves += 1
        got = None
        for k in range(len(order), 0, -1):
            got = _try(mission, ordered_targets[:mid], order[:k], time_limit)
            if got is not None:
                break
        if got is not None:
            lo, found = mid, got
        else:
            hi = mid
    return Reassignment(
        found[0],
        tuple(ordered_targets[:lo]),
        tuple(ordered_targets[lo:]),
        found[1],
        solves,
    )
