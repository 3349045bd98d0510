"""Verdict IR: output of verification, input of emission (manifest) and of the CLI."""

from __future__ import annotations

from dataclasses import dataclass

from missionc.diagnostics import Diagnostic


@dataclass(frozen=True, slots=True)
class ClauseResult:
    """Exact robustness of one named clause, where (time, drone) it is worst, and the region
    whose predicate decides it (for obs[d]: the obstacle the drone comes closest to)."""

    name: str
    robustness: float
    worst_time: float
    drone: str | None
    region: str | None = None

    @property
    def satisfied(self) -> bool:
        return self.robustness > 0.0


@dataclass(frozen=True, slots=True)
class LimitCheck:
    """A dynamic limit re-checked on the continuous profile: peak value against the limit."""

    drone: str
    quantity: str
    peak: float
    limit: float
    time: float

    @property
    def ok(self) -> bool:
        return self.peak <= self.limit * (1.0 + 1e-6)


@dataclass(frozen=True, slots=True)
class Clearance:
    """The closest any drone comes to an obstacle of one kind: its outside margin (m, ≤ the
    distance), the obstacle, the drone and the time."""

    kind: str
    margin: float
    obstacle: str
    drone: str
    time: float


@dataclass(frozen=True, slots=True)
class Verdict:
    """The verifier's answer: satisfied iff robustness ≥ ε, every limit holds and the checks
    between samples found nothing; `diagnostics` holds every finding (MC4xx), empty if so."""

    satisfied: bool
    robustness: float
    epsilon: float
    sample_period: float
    clauses: tuple[ClauseResult, ...]
    limits: tuple[LimitCheck, ...]
    diagnostics: tuple[Diagnostic, ...] = ()
    clearances: tuple[Clearance, ...] = ()
    """Per obstacle kind, the closest approach of the drones (`missionc.verify.clearance`)."""
