"""Knobs and log of the trajectory stage, shared by its two formulations.

Input: none (defaults) or a caller's choices. Output: `TrajectorySettings` (what the mission
file does not set), `StageLog` (one entry per NLP solved) and `nlp_stride` (how many dense
samples apart the NLP's samples are).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from missionc.ir.mission import Mission
from missionc.trajectory.epigraph import GroupSolution
from missionc.trajectory.terms import Nearness
from missionc.vehicle.clock import samples_per_period


@dataclass(frozen=True, slots=True)
class TrajectorySettings:
    """Knobs of the trajectory stage that the mission file does not set."""

    nlp_samples_per_period: int = 4
    decompose: bool = True
    hessian: str = "exact"
    """IPOPT Hessian: "exact" (few iterations, CasADi builds it slowly) or "limited-memory"."""
    refine_rounds: int = 3
    conflict_rounds: int = 4
    max_seconds: float | None = None
    """IPOPT's CPU-time limit per NLP (None: only the iteration limit of the mission)."""
    sequential_rounds: int = 2
    """Conflict rounds that re-solve one drone per pair before joint re-solves take over."""
    nearness: Nearness = field(default_factory=Nearness)


@dataclass(frozen=True, slots=True)
class StageLog:
    """What the stage did: one entry per NLP (group, ρ, iterations, seconds)."""

    solutions: tuple[GroupSolution, ...]
    seconds: float


def nlp_stride(mission: Mission, settings: TrajectorySettings) -> int:
    """Dense samples per NLP sample: the NLP constrains every stride-th dense sample, at
    least `nlp_samples_per_period` per period (the next divisor of the samples per period)."""
    per = samples_per_period(mission.timing.period, mission.timing.sample_period)
    want = max(1, min(per, settings.nlp_samples_per_period))
    while per % want:
        want += 1
    return per // want
