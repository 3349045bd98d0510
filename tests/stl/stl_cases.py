"""A small hand-made mission, plan and trajectory for clause-by-clause robustness tests.

Workspace [0, 20] × [0, 10] × [0, 10]; obstacle `ob` [8, 12] × [4, 6] × [0, 6]; stations
rs1 [0, 2]² × [0, 1] (home of d1) and rs2 [0, 2] × [8, 10] × [0, 1] (home of d2); targets q1
[4, 5]³ and q2 [15, 16] × [4, 5] × [4, 5]. Horizon 20 s, T_ins = T_rs = 2 s, T_s = 0.5 s.
d1 (capacity 1) installs q1 over [4, 6], lands at 7, refills until 9, installs q2 over
[12, 14], lands at 16 and stays home; d2 never flies.
"""

from __future__ import annotations

import numpy as np

from missionc.ir.mission import (
    Box,
    Drone,
    Mission,
    ObjectiveKind,
    Obstacle,
    Origin,
    Safety,
    Station,
    Target,
    Timing,
)
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.stl.signals import Signals, signals_from_plan

TS = 0.5
TIMES = np.arange(41) * TS
PAD1 = (1.0, 1.0, 0.5)
PAD2 = (1.0, 9.0, 0.5)
Q1 = (4.5, 4.5, 4.5)
Q2 = (15.5, 4.5, 4.5)


def mission() -> Mission:
    rs1 = Station("rs1", Box((0.0, 0.0, 0.0), (2.0, 2.0, 1.0)))
    rs2 = Station("rs2", Box((0.0, 8.0, 0.0), (2.0, 10.0, 1.0)))
    drones = (
        Drone("d1", "rs1", "rs1", 1, (3.0, 3.0, 2.0), (2.0, 2.0, 2.0), PAD1),
        Drone("d2", "rs2", "rs2", 1, (3.0, 3.0, 2.0), (2.0, 2.0, 2.0), PAD2),
    )
    return Mission(
        name="tiny",
        source_file="tiny.yaml",
        source_sha256="",
        origin=Origin(0.0, 0.0, 0.0),
        workspace=Box((0.0, 0.0, 0.0), (20.0, 10.0, 10.0)),
        obstacles=(Obstacle("ob", Box((8.0, 4.0, 0.0), (12.0, 6.0, 6.0))),),
        stations=(rs1, rs2),
        homes=(),
        targets=(
            Target("q1", Box((4.0, 4.0, 4.0), (5.0, 5.0, 5.0))),
            Target("q2", Box((15.0, 4.0, 4.0), (16.0, 5.0, 5.0))),
        ),
        drones=drones,
        timing=Timing(20.0, 2.0, 2.0, 1.0, TS),
        safety=Safety(1.0, 0.05),
    )


def plan() -> Plan:
    s0 = Sortie("d1", 0, "rs1", "rs1", 3.0, 7.0, 9.0, (Visit("q1", 4.0, 6.0),), 10.0)
    s1 = Sortie("d1", 1, "rs1", "rs1", 9.0, 16.0, 16.0, (Visit("q2", 12.0, 14.0),), 30.0)
    return Plan(
        "tiny",
        ObjectiveKind.MAKESPAN,
        16.0,
        16.0,
        0.0,
        SolveStatus.OPTIMAL,
        (DronePlan("d1", "rs1", "rs1", (s0, s1)), DronePlan("d2", "rs2", "rs2", ())),
        40.0,
        16.0,
    )


def good_positions() -> dict[str, np.ndarray]:
    """d1 on its pad, at q1's centre over [4, 6], at q2's centre over [12, 14]; d2 at home.
    (Teleporting between samples is fine for STL: only samples are read.)"""
    p1 = np.tile(PAD1, (TIMES.shape[0], 1))
    p1[(TIMES >= 4.0) & (TIMES <= 6.0)] = Q1
    p1[(TIMES >= 12.0) & (TIMES <= 14.0)] = Q2
    p2 = np.tile(PAD2, (TIMES.shape[0], 1))
    return {"d1": p1, "d2": p2}


def signals(positions: dict[str, np.ndarray] | None = None) -> Signals:
    return signals_from_plan(mission(), plan(), TIMES, positions or good_positions())


def at(t: float) -> int:
    return round(t / TS)
