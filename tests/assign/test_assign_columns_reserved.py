"""Leg times leave room for the take-off climb and landing flare the trajectory stage flies:
at least the column periods plus the fastest flight between them.

Test data: tests/assign/data/short_climb.yaml (a reduced sweep mission whose first legs are
short and whose drones climb faster than PX4's take-off speed).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from missionc.assign import assign
from missionc.assign.legs import fastest_time, periods
from missionc.check.mission_file import load_mission
from missionc.trajectory import optimise
from missionc.vehicle.takeoff_landing import (
    climb_periods,
    climb_top,
    flare_periods,
    flare_top,
    landing_spot,
)
from missionc.verify import require_verified

DATA = Path(__file__).resolve().parent / "data" / "short_climb.yaml"


def test_first_and_last_legs_leave_room_for_the_columns() -> None:
    mission = load_mission(DATA)
    plan = assign(mission)
    T = mission.timing.period
    flown = 0
    for dp in plan.drones:
        drone = mission.drone(dp.drone)
        v, a = np.array(drone.v_max), np.array(drone.a_max)
        here = np.array(drone.pad)
        for s in dp.sorties:
            assert s.visits
            first = np.array(mission.target(s.visits[0].target).box.center)
            top = here + np.array([0.0, 0.0, climb_top(mission)])
            fly = int(periods(fastest_time(first - top, v, a), T))
            need = climb_periods(mission, drone) + fly
            assert round((s.visits[0].start - s.takeoff) / T) >= need
            last = np.array(mission.target(s.visits[-1].target).box.center)
            spot = np.array(landing_spot(mission, drone, s.end_station))
            flare = spot + np.array([0.0, 0.0, flare_top(mission)])
            fly = int(periods(fastest_time(flare - last, v, a), T))
            need = fly + flare_periods(mission, drone)
            assert round((s.land - s.visits[-1].end) / T) >= need
            here = spot
            flown += 1
    assert flown >= 2


def test_short_first_legs_build_and_verify() -> None:
    mission = load_mission(DATA)
    plan = assign(mission)
    trajectory = optimise(mission, plan)
    verdict = require_verified(mission, plan, trajectory)
    assert verdict.satisfied and verdict.robustness >= mission.safety.epsilon
