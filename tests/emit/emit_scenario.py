"""Hand-built Mission, Plan, Trajectory and Verdict for the emission tests.

Two towers 25 m apart with a shield wire at 10 m, targets 1.2 m above the wire, two stations.
Drones follow straight polylines between key points with cosine easing (zero velocity at the
keys), so the paths are known exactly; waypoints every T = 1 s, sampled by the project's
quintic primitives.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from missionc.ir.mission import (
    AltitudeMode,
    Box,
    Drone,
    Export,
    Firmware,
    Mission,
    ObjectiveKind,
    Obstacle,
    ObstacleKind,
    Origin,
    PowerLine,
    Safety,
    Station,
    Target,
    Timing,
    Tower,
    Vec3,
    Wire,
)
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.ir.span import Span
from missionc.ir.trajectory import DroneTrajectory, SolverReport, Trajectory
from missionc.ir.verdict import ClauseResult, LimitCheck, Verdict

FILE = "scenario.yaml"
HORIZON = 70.0


def span(line: int) -> Span:
    return Span(FILE, line, 3, line, 10)


def _box(center: Vec3, size: Vec3) -> Box:
    return Box(
        tuple(c - s / 2 for c, s in zip(center, size, strict=True)),  # type: ignore[arg-type]
        tuple(c + s / 2 for c, s in zip(center, size, strict=True)),  # type: ignore[arg-type]
    )


TARGETS = {"t1": 5.0, "t2": 10.0, "t3": 15.0, "t4": 20.0, "t5": 7.5, "t9": None}
HOLD_Z = 11.2


def _target(name: str, line: int) -> Target:
    if name == "t9":
        return Target("t9", _box((28.0, 3.0, 5.0), (0.6, 0.6, 0.6)), span(line))
    x = TARGETS[name]
    assert x is not None
    return Target(name, _box((x, 0.0, HOLD_Z), (0.6, 0.6, 0.6)), span(line), (x, 0.0, 10.0))


def mission(
    firmware: Firmware = Firmware.ARDUPILOT,
    altitude_mode: AltitudeMode = AltitudeMode.RELATIVE,
    tolerance: float = 0.25,
    nav_delay: bool = True,
    drones: Sequence[str] = ("d1", "d2"),
) -> Mission:
    towers = (
        Tower("tw1", (0.0, 0.0, 0.0), 10.0, (1.0, 1.0), span(5)),
        Tower("tw2", (25.0, 0.0, 0.0), 10.0, (1.0, 1.0), span(6)),
    )
    obstacles = (
        Obstacle("tw1", _box((0.0, 0.0, 5.0), (1.0, 1.0, 10.0)), ObstacleKind.TOWER, span(5)),
        Obstacle("tw2", _box((25.0, 0.0, 5.0), (1.0, 1.0, 10.0)), ObstacleKind.TOWER, span(6)),
        Obstacle("sw", Box((0.5, -0.15, 9.5), (24.5, 0.15, 10.3)), ObstacleKind.WIRE, span(8)),
    )
    all_drones = {
        "d1": Drone(
            "d1", "rs1", "rs1", 2, (3.0, 3.0, 2.0), (1.0, 1.0, 1.0), (5.5, -7.5, 0.5), span=span(20)
        ),
        "d2": Drone(
            "d2",
            "rs2",
            "rs2",
            2,
            (3.0, 3.0, 2.0),
            (1.0, 1.0, 1.0),
            (19.5, -7.5, 0.5),
            span=span(21),
        ),
        "d3": Drone(
            "d3",
            "rs2",
            "rs2",
            2,
            (3.0, 3.0, 2.0),
            (1.0, 1.0, 1.0),
            (21.0, -6.0, 0.5),
            span=span(22),
        ),
    }
    return Mission(
        name="emit_scenario",
        source_file=FILE,
        source_sha256="0" * 63 + "1",
        origin=Origin(37.41, -6.002, 20.0),
        workspace=Box((-6.0, -14.0, 0.0), (31.0, 6.0, 14.0)),
        obstacles=obstacles,
        stations=(
            Station("rs1", Box((3.0, -10.0, 0.0), (8.0, -5.0, 1.0)), span(15)),
            Station("rs2", Box((17.0, -10.0, 0.0), (22.0, -5.0, 1.0)), span(16)),
        ),
        homes=(),
        targets=tuple(_target(n, 10 + i) for i, n in enumerate(sorted(TARGETS))),
        drones=tuple(all_drones[d] for d in drones),
        timing=Timing(horizon=HORIZON, t_install=3.0, t_refill=5.0, period=1.0, sample_period=0.05),
        safety=Safety(separation=1.0, epsilon=0.05),
        export=Export(
            firmware=firmware,
            altitude_mode=altitude_mode,
            cruise_speed=1.5,
            nav_delay=nav_delay,
            path_tolerance=tolerance,
        ),
        powerline=PowerLine(towers, (Wire("sw", ((0.5, 0.0, 10.0), (24.5, 0.0, 10.0))),)),
        span=span(1),
    )


Key = tuple[float, Vec3]


def _eased(keys: Sequence[Key], horizon: float) -> DroneTrajectory:
    """Waypoints at integer times along the key polyline (cosine easing, still at keys)."""
    pos: list[Vec3] = []
    vel: list[Vec3] = []
    for k in range(int(horizon) + 1):
        t = float(k)
        if t <= keys[0][0]:
            pos.append(keys[0][1])
            vel.append((0.0, 0.0, 0.0))
            continue
        if t >= keys[-1][0]:
            pos.append(keys[-1][1])
            vel.append((0.0, 0.0, 0.0))
            continue
        i = max(j for j in range(len(keys) - 1) if keys[j][0] <= t)
        (t0, a), (t1, b) = keys[i], keys[i + 1]
        s = (t - t0) / (t1 - t0)
        f = (1 - math.cos(math.pi * s)) / 2
        df = math.pi / (2 * (t1 - t0)) * math.sin(math.pi * s)
        pos.append(tuple(ai + (bi - ai) * f for ai, bi in zip(a, b, strict=True)))  # type: ignore[misc]
        vel.append(tuple((bi - ai) * df for ai, bi in zip(a, b, strict=True)))  # type: ignore[misc]
    return DroneTrajectory("?", tuple(pos), tuple(vel))


def _named(dt: DroneTrajectory, name: str) -> DroneTrajectory:
    return DroneTrajectory(name, dt.positions, dt.velocities)


P1 = (5.5, -7.5, 0.5)
P2 = (19.5, -7.5, 0.5)
P3 = (21.0, -6.0, 0.5)

KEYS: dict[str, list[Key]] = {
    "d1": [
        (2.0, P1),
        (6.0, (5.5, -7.5, 5.0)),
        (10.0, (5.5, -7.5, HOLD_Z)),
        (14.0, (5.0, 0.0, HOLD_Z)),
        (17.0, (5.0, 0.0, HOLD_Z)),
        (20.0, (10.0, 0.0, HOLD_Z)),
        (23.0, (10.0, 0.0, HOLD_Z)),
        (28.0, (6.0, -7.5, HOLD_Z)),
        (34.0, (6.0, -7.5, 0.5)),
        (40.0, (6.0, -7.5, 0.5)),
        (46.0, (7.0, -7.5, HOLD_Z)),
        (50.0, (7.5, 0.0, HOLD_Z)),
        (53.0, (7.5, 0.0, HOLD_Z)),
        (58.0, (5.5, -7.5, HOLD_Z)),
        (64.0, P1),
    ],
    "d2": [
        (0.0, P2),
        (8.0, (19.5, -7.5, HOLD_Z)),
        (14.0, (15.0, 0.0, HOLD_Z)),
        (17.0, (15.0, 0.0, HOLD_Z)),
        (20.0, (20.0, 0.0, HOLD_Z)),
        (23.0, (20.0, 0.0, HOLD_Z)),
        (28.0, (19.5, -7.5, HOLD_Z)),
        (34.0, P2),
    ],
    # Around the corner of tower tw2 to a target behind it, and back the same way.
    "d3": [
        (0.0, P3),
        (6.0, (21.0, -6.0, 5.0)),
        (10.0, (23.0, -2.0, 5.0)),
        (14.0, (26.5, -2.5, 5.0)),
        (19.0, (28.0, 3.0, 5.0)),
        (22.0, (28.0, 3.0, 5.0)),
        (27.0, (26.5, -2.5, 5.0)),
        (31.0, (23.0, -2.0, 5.0)),
        (35.0, (21.0, -6.0, 5.0)),
        (41.0, P3),
    ],
}

SORTIES: dict[str, tuple[Sortie, ...]] = {
    "d1": (
        Sortie(
            "d1",
            0,
            "rs1",
            "rs1",
            2.0,
            34.0,
            39.0,
            (Visit("t1", 14.0, 17.0), Visit("t2", 20.0, 23.0)),
            40.0,
        ),
        Sortie("d1", 1, "rs1", "rs1", 40.0, 64.0, 64.0, (Visit("t5", 50.0, 53.0),), 35.0),
    ),
    "d2": (
        Sortie(
            "d2",
            0,
            "rs2",
            "rs2",
            0.0,
            34.0,
            34.0,
            (Visit("t3", 14.0, 17.0), Visit("t4", 20.0, 23.0)),
            38.0,
        ),
    ),
    "d3": (Sortie("d3", 0, "rs2", "rs2", 0.0, 41.0, 41.0, (Visit("t9", 19.0, 22.0),), 30.0),),
}


def plan(drones: Sequence[str] = ("d1", "d2")) -> Plan:
    station = {"d1": "rs1", "d2": "rs2", "d3": "rs2"}
    dps = tuple(DronePlan(d, station[d], station[d], SORTIES[d]) for d in drones)
    return Plan(
        mission="emit_scenario",
        objective_kind=ObjectiveKind.MAKESPAN,
        objective=64.0,
        bound=64.0,
        gap=0.0,
        status=SolveStatus.OPTIMAL,
        drones=dps,
        total_distance=sum(p.length for p in dps),
        makespan=max(p.finish for p in dps),
    )


def trajectory(drones: Sequence[str] = ("d1", "d2")) -> Trajectory:
    return Trajectory(
        mission="emit_scenario",
        period=1.0,
        drones=tuple(_named(_eased(KEYS[d], HORIZON), d) for d in drones),
        formulation="epigraph",
        reports=(SolverReport("fleet", "Solve_Succeeded", True, 42, -0.31),),
    )


def verdict() -> Verdict:
    return Verdict(
        satisfied=True,
        robustness=0.3,
        epsilon=0.05,
        sample_period=0.05,
        clauses=(
            ClauseResult("ws", 0.5, 0.0, "d1"),
            ClauseResult("obs", 0.3, 18.5, "d1", "sw"),
            ClauseResult("dis", 4.0, 20.0, None),
        ),
        limits=(LimitCheck("d1", "speed", 1.2, 1.5, 12.0),),
    )


def build(
    drones: Sequence[str] = ("d1", "d2"), **kw: object
) -> tuple[Mission, Plan, Trajectory, Verdict]:
    return mission(drones=drones, **kw), plan(drones), trajectory(drones), verdict()  # type: ignore[arg-type]
