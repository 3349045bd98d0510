"""The initial guess flies a leg over the top in the time the assignment gave it.

Test data: fixtures/paper_mockup.yaml (its first drone, with other limits) and one tower box.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from missionc.assign.legs import Obstacles, detour, leg_table
from missionc.check.mission_file import load_mission
from missionc.trajectory.guess import leg_path, velocities_from_positions
from missionc.vehicle.legtime import travel_time

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def test_the_guess_of_a_detour_keeps_v_max_in_the_assignments_time() -> None:
    drone = dataclasses.replace(
        load_mission(FIXTURES / "paper_mockup.yaml").drones[0],
        v_max=(8.0, 8.0, 3.0),
        a_max=(3.0, 3.0, 2.0),
    )
    v, a, period = np.array(drone.v_max), np.array(drone.a_max), 0.5
    obs = Obstacles.from_boxes([((48.0, -2.0, 0.0), (52.0, 2.0, 30.0))], top=80.0, margin=0.5)
    p, q = np.array([0.0, 0.0, 5.0]), np.array([100.0, 0.0, 8.0])
    k = int(leg_table(p[None], q[None], obs).times(v, a, period)[0, 0])
    pieces = np.diff(np.stack(detour(p, q, obs)), axis=0)
    assert k * period >= float(travel_time(pieces, v, a)) > (k - 1) * period
    path = leg_path(p, q, 0, k, drone, obs, period)
    assert path[:, 2].max() > 30.5  # over the tower
    vel = velocities_from_positions(path, period)
    assert np.all(np.abs(vel).max(axis=0) <= v * 1.02)
    # the same leg in half the time would break them (the test can fail)
    fast = velocities_from_positions(leg_path(p, q, 0, k // 2, drone, obs, period), period)
    assert np.any(np.abs(fast).max(axis=0) > v * 1.02)
