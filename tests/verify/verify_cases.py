"""Hand-built Mission IR for the verifier's tests (legitimate test data, no loader)."""

from __future__ import annotations

from missionc.ir.mission import (
    Box,
    Drone,
    DroneRole,
    Mission,
    ObjectiveKind,
    Obstacle,
    Origin,
    Safety,
    Station,
    Target,
    Timing,
)
from missionc.ir.plan import Plan, SolveStatus
from missionc.ir.trajectory import DroneTrajectory, Trajectory


def tiny_mission(
    *,
    obstacles: tuple[Obstacle, ...] = (Obstacle("blk", Box((4.0, -1.0, 0.0), (6.0, 1.0, 3.0))),),
    targets: tuple[Target, ...] = (Target("t1", Box((9.7, -0.3, 2.7), (10.3, 0.3, 3.3))),),
    separation: float = 1.0,
    horizon: float = 30.0,
    reserve: bool = False,
    sample_period: float = 0.05,
) -> Mission:
    """Two drones at one station near the origin, one obstacle block, one target."""
    drones = [
        Drone("d1", "rs1", "rs1", 2, (2.0, 2.0, 1.0), (1.0, 1.0, 1.0), (0.0, -4.0, 0.5)),
        Drone("d2", "rs1", "rs1", 2, (2.0, 2.0, 1.0), (1.0, 1.0, 1.0), (2.0, -4.0, 0.5)),
    ]
    if reserve:
        drones.append(
            Drone(
                "d3",
                "rs1",
                "rs1",
                2,
                (2.0, 2.0, 1.0),
                (1.0, 1.0, 1.0),
                (1.0, -5.0, 0.5),
                role=DroneRole.RESERVE,
            )
        )
    return Mission(
        name="tiny",
        source_file="tiny.yaml",
        source_sha256="0" * 64,
        origin=Origin(0.0, 0.0, 0.0),
        workspace=Box((-5.0, -8.0, 0.0), (15.0, 5.0, 8.0)),
        obstacles=obstacles,
        stations=(Station("rs1", Box((-1.0, -6.0, 0.0), (3.0, -3.0, 1.0))),),
        homes=(),
        targets=targets,
        drones=tuple(drones),
        timing=Timing(horizon=horizon, t_install=3.0, t_refill=2.0, sample_period=sample_period),
        safety=Safety(separation=separation, epsilon=0.05),
    )


def straight_trajectory(
    mission: Mission,
    starts: dict[str, tuple[float, float, float]],
    velocity: dict[str, tuple[float, float, float]],
) -> Trajectory:
    """Every drone at constant velocity from its start (δ = 0: straight primitives); drones
    not named stay at their pads."""
    n = round(mission.timing.horizon / mission.timing.period)
    T = mission.timing.period
    out = []
    for d in mission.drones:
        p0 = starts.get(d.name, d.pad)
        v = velocity.get(d.name, (0.0, 0.0, 0.0))
        pos = tuple(
            (p0[0] + k * T * v[0], p0[1] + k * T * v[1], p0[2] + k * T * v[2]) for k in range(n + 1)
        )
        out.append(DroneTrajectory(d.name, pos, tuple(v for _ in range(n + 1))))
    return Trajectory(mission.name, T, tuple(out), "test")


def empty_plan(mission: Mission) -> Plan:
    return Plan(
        mission.name, ObjectiveKind.MAKESPAN, 0.0, 0.0, 0.0, SolveStatus.OPTIMAL, (), 0.0, 0.0
    )
