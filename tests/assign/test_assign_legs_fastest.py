"""No leg is timed faster than the trajectory's primitives can fly it.

Test data: tests/assign/data/slow_accel.yaml (a reduced sweep mission: diverters 18.6 m apart
at 1.4 m/s², where the per-axis estimate of a hold-to-hold leg, 8.76 s, is below the fastest
flight of the primitives, 9.04 s: the NLP could not keep ρ ≥ ε in the holds, MC404).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from missionc.assign import assign
from missionc.assign.legs import fastest_time, periods
from missionc.assign.trips import geometry
from missionc.check.mission_file import load_mission
from missionc.trajectory import optimise
from missionc.verify import require_verified

DATA = Path(__file__).resolve().parent / "data" / "slow_accel.yaml"


def test_hold_to_hold_legs_take_at_least_the_fastest_flight() -> None:
    mission = load_mission(DATA)
    geo = geometry(mission)
    centres = np.array([t.box.center for t in mission.targets])
    delta = centres[None, :, :] - centres[:, None, :]
    for d, drone in enumerate(mission.drones):
        v, a = np.array(drone.v_max), np.array(drone.a_max)
        quick = periods(fastest_time(delta, v, a), mission.timing.period)
        assert np.all(geo.t_tt[d] >= quick)
        # the bound is what times some real legs (the estimate alone would be shorter)
        assert np.any((geo.t_tt[d] == quick) & (quick > 0))


def test_slow_acceleration_mission_builds_and_verifies() -> None:
    mission = load_mission(DATA)
    plan = assign(mission)
    trajectory = optimise(mission, plan)
    verdict = require_verified(mission, plan, trajectory)
    assert verdict.satisfied and verdict.robustness >= mission.safety.epsilon
