"""Reassign the targets left by an event to the drones still available.

Input: the Mission, the names of the targets to place and the candidate drones, each with the
station and pad it takes off from and the time it is ready (a multiple of T). Output: a
`Reassignment`: new sorties per drone on the mission clock, or the largest share of the
targets that fits (MC601 is reported by the caller).

Method: the assignment stage (`missionc.assign.assign`) runs once on a sub-mission of the
remaining targets over the whole horizon, in which every candidate is an active drone at rest
at its pad, available from its ready time (`Drone.available_from`): each drone is planned
with the part of the horizon it really has, and its sorties are already on the mission clock.
A candidate that stands at a station other than its home and gets no target is left there
(its ferry home is dropped: its day ends at that station); since that ferry counted in the
makespan the solve minimised, the targets are then solved once more without such drones and
the plan that finishes first is kept. When the targets do not all fit, the largest leading
share (line order) that does is found by bisection. `without_stations` gives the mission the
new sorties are planned in once stations have closed.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection, Sequence
from dataclasses import dataclass

import numpy as np

from missionc.diagnostics import MissionError
from missionc.ir.mission import DroneRole, Mission, Vec3
from missionc.ir.plan import Plan, Sortie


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
    """The mission of the remaining targets flown by the candidates, each from rest at its
    pad, available from its ready time."""
    keep = set(targets)
    drones = tuple(
        dataclasses.replace(
            mission.drone(c.drone),
            start=c.station,
            pad=c.pad,
            role=DroneRole.ACTIVE,
            available_from=c.ready,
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


Placed = tuple[tuple[tuple[str, tuple[Sortie, ...]], ...], float]
"""Sorties per drone (mission clock) and the time the last one lands."""


def _solve(
    mission: Mission,
    targets: Sequence[str],
    candidates: Sequence[Candidate],
    time_limit: float,
) -> tuple[Placed, tuple[str, ...]] | None:
    """The sorties placing `targets` on the candidates and the drones whose ferry home (their
    only flight) was dropped, or None when the sub-mission has no plan."""
    from missionc.assign import assign

    chosen = [c for c in candidates if c.ready < mission.timing.horizon]
    if not chosen:
        return None
    sub = sub_mission(mission, targets, chosen, mission.timing.horizon)
    try:
        plan: Plan = assign(sub, time_limit=time_limit)
    except MissionError:
        return None
    out = []
    idle: list[str] = []
    finish = 0.0
    for c in chosen:
        ss = plan.drone_plan(c.drone).sorties
        if ss and not any(s.visits for s in ss):
            ss = ()  # no target: it stays where it stands
            idle.append(c.drone)
        if ss:
            finish = max(finish, ss[-1].land)
        out.append((c.drone, ss))
    return (tuple(out), finish), tuple(idle)


def _place(
    mission: Mission, targets: Sequence[str], order: Sequence[Candidate], time_limit: float
) -> tuple[Placed | None, int]:
    """The best placement of `targets` (see the module docstring) and the solves it took."""
    got = _solve(mission, targets, order, time_limit)
    if got is None or not got[1]:
        return (got[0] if got else None), 1
    rest = [c for c in order if c.drone not in got[1]]
    again = _solve(mission, targets, rest, time_limit) if rest else None
    if again is not None and again[0][1] < got[0][1] - 1e-9:
        return again[0], 2
    return got[0], 2


def reassign(
    mission: Mission,
    targets: Sequence[str],
    candidates: Sequence[Candidate],
    *,
    time_limit: float = 10.0,
    partial: bool = True,
) -> Reassignment:
    """Place `targets` on the candidates (see the module docstring). When they do not all fit
    and `partial`, the largest leading share (line order) that fits is returned with the rest
    in `unplaced`."""
    order = sorted(candidates, key=lambda c: (c.ready, c.drone))
    ordered_targets = [t.name for t in mission.targets if t.name in set(targets)]
    if not ordered_targets:
        return Reassignment((), (), (), 0.0, 0)
    best, solves = _place(mission, ordered_targets, order, time_limit)
    if best is not None:
        return Reassignment(best[0], tuple(ordered_targets), (), best[1], solves)
    if not partial or not order:
        return Reassignment((), (), tuple(ordered_targets), 0.0, solves)
    lo, hi = 0, len(ordered_targets)  # lo: a count known to fit (0 always does)
    found: Placed = ((), 0.0)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        got, n = _place(mission, ordered_targets[:mid], order, time_limit)
        solves += n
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
