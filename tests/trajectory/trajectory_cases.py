"""Hand-built plans for the trajectory tests (legitimate test data, no assignment stage).

`simple_plan` times each leg with the assignment's leg-time estimate (over obstacles when the
straight leg crosses one), rounded up to whole periods, plus `slack` periods."""

from __future__ import annotations

import math

import numpy as np

from missionc.assign.legs import detour
from missionc.ir.mission import Mission, ObjectiveKind
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.trajectory.guess import obstacle_set
from missionc.vehicle.legtime import axis_time
from missionc.vehicle.takeoff_landing import climb_periods, flare_periods, landing_spot


def simple_plan(
    mission: Mission,
    *,
    routes: dict[str, list[tuple[str, list[str], str]]],
    slack: int = 1,
    start: dict[str, float] | None = None,
) -> Plan:
    """routes: drone → [(start station, [targets], end station), ...] flown back to back."""
    T = mission.timing.period
    obs = obstacle_set(mission)
    plans = []
    makespan = 0.0
    for name in sorted(routes):
        drone = mission.drone(name)
        vmax, amax = np.asarray(drone.v_max), np.asarray(drone.a_max)
        here = np.asarray(drone.pad)
        t = (start or {}).get(name, 0.0)
        sorties = []
        for i, (s0, targets, s1) in enumerate(routes[name]):
            takeoff = t
            t += climb_periods(mission, drone) * T  # the vertical take-off column
            visits = []
            length = 0.0
            for tg in targets:
                c = np.asarray(mission.target(tg).box.center)
                pts = np.stack(detour(here, c, obs))
                secs = float(np.sum(axis_time(np.diff(pts, axis=0), vmax, amax)))
                length += float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
                t += (math.ceil(secs / T - 1e-9) + slack) * T
                hold = math.ceil(mission.timing.t_install / T - 1e-9) * T
                visits.append(Visit(tg, t, t + hold))
                t += hold
                here = c
            spot = np.asarray(landing_spot(mission, drone, s1))
            pts = np.stack(detour(here, spot, obs))
            secs = float(np.sum(axis_time(np.diff(pts, axis=0), vmax, amax)))
            t += (math.ceil(secs / T - 1e-9) + slack + flare_periods(mission, drone)) * T
            land = t
            refill = land + math.ceil(mission.timing.t_refill / T - 1e-9) * T
            sorties.append(Sortie(name, i, s0, s1, takeoff, land, refill, tuple(visits), length))
            t = refill
            here = spot
        makespan = max(makespan, sorties[-1].land if sorties else 0.0)
        plans.append(DronePlan(name, drone.start, routes[name][-1][2], tuple(sorties)))
    return Plan(
        mission.name,
        ObjectiveKind.MAKESPAN,
        makespan,
        makespan,
        0.0,
        SolveStatus.OPTIMAL,
        tuple(plans),
        0.0,
        makespan,
    )


def crossing_mission(*, reserve: bool = True) -> Mission:
    """Two drones on one station whose straight legs to their targets cross at the same time
    (d1 from the left pad to the right target, d2 the other way), a block obstacle beside the
    right target, and optionally a reserve drone on the station."""
    from missionc.ir.mission import (
        Box,
        Drone,
        DroneRole,
        Obstacle,
        Origin,
        Safety,
        Station,
        Target,
        Timing,
    )

    def drone(name: str, pad: tuple[float, float, float], role: DroneRole) -> Drone:
        return Drone(name, "rs1", "rs1", 2, (2.0, 2.0, 1.0), (1.0, 1.0, 1.0), pad, role=role)

    drones = [drone("d1", (0.0, -4.0, 0.5), DroneRole.ACTIVE)]
    drones.append(drone("d2", (2.0, -4.0, 0.5), DroneRole.ACTIVE))
    if reserve:
        drones.append(drone("d3", (1.0, -5.5, 0.5), DroneRole.RESERVE))
    return Mission(
        name="crossing",
        source_file="crossing.yaml",
        source_sha256="0" * 64,
        origin=Origin(0.0, 0.0, 0.0),
        workspace=Box((-6.0, -8.0, 0.0), (12.0, 6.0, 8.0)),
        obstacles=(Obstacle("blk", Box((4.0, -1.0, 0.0), (6.0, 1.0, 3.0))),),
        stations=(Station("rs1", Box((-1.0, -6.0, 0.0), (3.0, -3.0, 1.0))),),
        homes=(),
        targets=(
            Target("tl", Box((-2.3, 1.7, 2.7), (-1.7, 2.3, 3.3))),
            Target("tr", Box((3.7, 1.7, 2.7), (4.3, 2.3, 3.3))),
        ),
        drones=tuple(drones),
        timing=Timing(horizon=40.0, t_install=3.0, t_refill=2.0),
        safety=Safety(separation=1.0, epsilon=0.05),
    )
