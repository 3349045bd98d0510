"""Plan IR: output of the assignment stage, input of the trajectory stage.

Every time is in seconds on the mission clock and is a multiple of `Timing.period` (T), so
that the trajectory stage can pin waypoint indices: a drone holds target j over the waypoint
indices [start/T, end/T]. Each sortie is: take off from `start_station` at `takeoff`, fly to
each visit in order, hold it for T_ins, fly to `end_station`, land at `land`; when another
sortie follows, the drone refills until `refill_end` = `land` + T_rs (rounded up to T).
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass

from missionc.ir.mission import ObjectiveKind


@dataclass(frozen=True, slots=True)
class Visit:
    """Target `target` held from `start` to `end` (end − start ≥ T_ins)."""

    target: str
    start: float
    end: float

    def __post_init__(self) -> None:
        if self.end < self.start:
            raise ValueError(f"visit of {self.target} ends before it starts")


@dataclass(frozen=True, slots=True)
class Sortie:
    drone: str
    index: int
    start_station: str
    end_station: str
    takeoff: float
    land: float
    refill_end: float
    visits: tuple[Visit, ...]
    length: float

    def __post_init__(self) -> None:
        if not self.takeoff <= self.land <= self.refill_end:
            raise ValueError(f"sortie {self.drone}#{self.index}: times out of order")
        times = [self.takeoff] + [t for v in self.visits for t in (v.start, v.end)] + [self.land]
        if any(b < a for a, b in itertools.pairwise(times)):
            raise ValueError(f"sortie {self.drone}#{self.index}: visits out of order")

    @property
    def targets(self) -> tuple[str, ...]:
        return tuple(v.target for v in self.visits)


@dataclass(frozen=True, slots=True)
class DronePlan:
    """The sorties of one drone in order; it ends the mission at `final_station`."""

    drone: str
    start_station: str
    final_station: str
    sorties: tuple[Sortie, ...]

    @property
    def finish(self) -> float:
        return self.sorties[-1].land if self.sorties else 0.0

    @property
    def length(self) -> float:
        return sum(s.length for s in self.sorties)


class SolveStatus(enum.Enum):
    OPTIMAL = "optimal"
    GAP_LIMIT = "gap_limit"
    WORK_LIMIT = "work_limit"
    """The deterministic work limits stopped the search with the gap above its target."""
    TIME_LIMIT = "time_limit"
    INFEASIBLE = "infeasible"


@dataclass(frozen=True, slots=True)
class Plan:
    """Who installs which diverter, in which sortie, and when. `bound` is a proven lower
    bound of the objective over every plan of the mission and `gap` is measured against it;
    OPTIMAL means the gap is within its target, WORK_LIMIT that the deterministic work limits
    stopped the search above it, TIME_LIMIT that the wall-clock safety net did (not
    reproducible)."""

    mission: str
    objective_kind: ObjectiveKind
    objective: float
    bound: float
    gap: float
    status: SolveStatus
    drones: tuple[DronePlan, ...]
    total_distance: float
    makespan: float
    candidate_bound: float = 0.0
    """Lower bound over the plans made of the stage's candidate sorties only (a restricted
    model: not a bound of the mission; `bound` is)."""

    def drone_plan(self, name: str) -> DronePlan:
        return next(p for p in self.drones if p.drone == name)

    def visits(self) -> tuple[tuple[str, int, Visit], ...]:
        """(drone, sortie index, visit) for every visit in the plan."""
        return tuple(
            (p.drone, s.index, v) for p in self.drones for s in p.sorties for v in s.visits
        )
