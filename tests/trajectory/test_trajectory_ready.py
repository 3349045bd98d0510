"""End to end with a drone that is available late (`available_from`): load → assign →
optimise → verify; the drone stays on its pad until its first take-off."""

from __future__ import annotations

import numpy as np

from missionc.assign import assign
from missionc.check.mission_file import load_mission_text
from missionc.trajectory import optimise
from missionc.verify import require_verified

LATE = """\
mission: late_drone
origin: {lat: 50.0, lon: 4.0, alt: 10.0}
workspace: {min: [-10, -20, 0], max: [40, 10, 20]}
stations:
  - {name: rs1, min: [0, -15, 0], max: [4, -11, 1]}
  - {name: rs2, min: [20, -15, 0], max: [24, -11, 1]}
targets:
  - {name: t1, min: [5, -0.5, 9.5], max: [6, 0.5, 10.5]}
  - {name: t2, min: [10, -0.5, 9.5], max: [11, 0.5, 10.5]}
  - {name: t3, min: [15, -0.5, 9.5], max: [16, 0.5, 10.5]}
  - {name: t4, min: [19, -0.5, 9.5], max: [20, 0.5, 10.5]}
drones:
  - {name: d1, start: rs1, capacity: 2, max_velocity: 2, max_acceleration: 1}
  - {name: d2, start: rs2, capacity: 2, max_velocity: 2, max_acceleration: 1,
     available_from: 20.5 s}
timing: {horizon: 2 min, install: 3, refill: 5}
safety: {separation: 1.0, epsilon: 0.05}
objective: {kind: makespan}
"""


def test_late_drone_waits_on_its_pad_and_the_build_verifies() -> None:
    m = load_mission_text(LATE, "late_drone.yaml")
    assert m.drone("d2").available_from == 20.5
    plan = assign(m)
    first = plan.drone_plan("d2").sorties[0]
    assert first.takeoff == 21.0  # 20.5 s rounded up to the 1 s period
    traj = optimise(m, plan)
    verdict = require_verified(m, plan, traj)
    assert verdict.robustness >= m.safety.epsilon
    pos = np.asarray(traj.drone("d2").positions)
    k = round(first.takeoff / traj.period)
    np.testing.assert_allclose(pos[: k + 1], np.tile(m.drone("d2").pad, (k + 1, 1)), atol=1e-9)
    assert np.abs(pos[k + 3] - np.asarray(m.drone("d2").pad)).max() > 0.1  # then it flies
