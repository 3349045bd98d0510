"""Trajectory IR: output of the trajectory stage, input of verification and emission.

Per drone, waypoints (position and velocity) every `period` seconds from t = 0 to the
horizon; between waypoints the motion is the quintic motion primitive of METHOD.md
(zero boundary acceleration), which `missionc.vehicle.primitives` samples densely.
"""

from __future__ import annotations

from dataclasses import dataclass

from missionc.ir.mission import Vec3


@dataclass(frozen=True, slots=True)
class DroneTrajectory:
    drone: str
    positions: tuple[Vec3, ...]
    velocities: tuple[Vec3, ...]

    def __post_init__(self) -> None:
        if len(self.positions) != len(self.velocities) or not self.positions:
            raise ValueError(f"{self.drone}: positions and velocities must match and be non-empty")


@dataclass(frozen=True, slots=True)
class SolverReport:
    """What IPOPT said about one solved (sub)problem."""

    name: str
    status: str
    success: bool
    iterations: int
    objective: float


@dataclass(frozen=True, slots=True)
class Trajectory:
    mission: str
    period: float
    drones: tuple[DroneTrajectory, ...]
    formulation: str
    reports: tuple[SolverReport, ...] = ()

    def drone(self, name: str) -> DroneTrajectory:
        return next(d for d in self.drones if d.drone == name)

    @property
    def n_periods(self) -> int:
        return len(self.drones[0].positions) - 1 if self.drones else 0
