"""Hand-built Mission IR for the assignment tests (no loader needed)."""

from __future__ import annotations

from missionc.ir.mission import (
    Box,
    Drone,
    DroneRole,
    Mission,
    Objective,
    ObjectiveKind,
    Obstacle,
    ObstacleKind,
    Origin,
    Safety,
    SolverOptions,
    Station,
    Target,
    Timing,
    Vec3,
)


def box(c: Vec3, half: float = 0.5) -> Box:
    return Box((c[0] - half, c[1] - half, c[2] - half), (c[0] + half, c[1] + half, c[2] + half))


def station(name: str, x: float, y: float) -> Station:
    return Station(name, Box((x - 2, y - 2, 0), (x + 2, y + 2, 1)))


def drone(
    name: str,
    st: Station,
    cap: int,
    *,
    role: DroneRole = DroneRole.ACTIVE,
    v: Vec3 = (2.0, 2.0, 1.0),
    a: float = 1.0,
    home: str | None = None,
) -> Drone:
    return Drone(name, st.name, home or st.name, cap, v, (a, a, a), st.box.center, role)


def mission(
    targets: list[Vec3],
    stations: list[Station],
    drones: list[Drone],
    *,
    kind: ObjectiveKind = ObjectiveKind.DISTANCE,
    horizon: float = 10_000.0,
    t_install: float = 3.0,
    t_refill: float = 5.0,
    obstacles: tuple[Obstacle, ...] = (),
    balance: float | None = None,
) -> Mission:
    tg = tuple(Target(f"t{k:02d}", box(p, 0.3), line_index=k) for k, p in enumerate(targets))
    return Mission(
        name="hand",
        source_file="<test>",
        source_sha256="0" * 64,
        origin=Origin(0.0, 0.0, 0.0),
        workspace=Box((-100, -100, 0), (1000, 100, 60)),
        obstacles=obstacles,
        stations=tuple(stations),
        homes=(),
        targets=tg,
        drones=tuple(drones),
        timing=Timing(horizon, t_install, t_refill),
        safety=Safety(1.0, 0.05),
        objective=Objective(kind=kind, balance=balance),
        solver=SolverOptions(assign_time_limit=30.0, assign_gap=1e-6),
    )


def wall(name: str, lo: Vec3, hi: Vec3) -> Obstacle:
    return Obstacle(name, Box(lo, hi), ObstacleKind.WIRE)
