"""Hand-built plans for the trajectory tests (legitimate test data, no assignment stage).

`simple_plan` times each leg with the assignment's leg-time estimate (over obstacles when the
straight leg crosses one), rounded up to whole periods, plus `slack` periods."""

from __future__ import annotations

import math

import numpy as np

from missionc.assign.legs import axis_time, detour
from missionc.ir.mission import Mission, ObjectiveKind
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.trajectory.guess import obstacle_set
from missionc.trajectory.windows import landing_spot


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
            t += (math.ceil(secs / T - 1e-9) + slack) * T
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
