"""The initial guess flies a leg over the top in the time the assignment gave it.

Test data: fixtures/paper_mockup.yaml (its first drone's limits) and one tower box.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from missionc.assign.legs import Obstacles, leg_table, periods
from missionc.check.mission_file import load_mission
from missionc.trajectory.guess import leg_path
from missionc.vehicle.legtime import rest_time

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def test_each_piece_of_a_detour_gets_at_least_its_own_time() -> None:
    drone = dataclasses.replace(
        load_mission(FIXTURES / "paper_mockup.yaml").drones[0],
        v_max=(8.0, 8.0, 3.0),
        a_max=(3.0, 3.0, 2.0),
    )
    v, a, period = np.array(drone.v_max), np.array(drone.a_max), 0.5
    obs = Obstacles.from_boxes([((48.0, -2.0, 0.0), (52.0, 2.0, 30.0))], top=80.0, margin=0.5)
    p, q = np.array([0.0, 0.0, 5.0]), np.array([100.0, 0.0, 8.0])
    k = int(leg_table(p[None], q[None], obs).times(v, a, period)[0, 0])
    path = leg_path(p, q, 0, k, drone, obs)
    cruise = float(path[:, 2].max())
    up = int(np.argmax(path[:, 0] > 0.0))  # the crossing starts: the climb is done
    across = int(np.argmax(path[:, 0] >= 100.0))  # the descent starts
    assert path[up - 1, 2] > cruise - 0.05 and path[across, 2] > cruise - 0.05
    assert np.all(np.diff(path[:up, 2]) >= 0.0) and np.all(np.diff(path[across:, 2]) <= 0.0)
    own = [
        float(rest_time(np.array(d), v, a))
        for d in ([0.0, 0.0, cruise - 5.0], [100.0, 0.0, 0.0], [0.0, 0.0, cruise - 8.0])
    ]
    # each piece spans at least its own rest-to-rest time (to the waypoint grid)
    assert up * period >= own[0]
    assert (across - up + 1) * period >= own[1]
    assert (k - across + 1) * period >= own[2]
    assert k == int(periods(sum(own), period))
