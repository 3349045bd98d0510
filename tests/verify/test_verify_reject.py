"""Trajectories the verifier must reject, each for the named reason."""

from __future__ import annotations

import pytest
from verify_cases import empty_plan, straight_trajectory, tiny_mission

from missionc.diagnostics import MissionError
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.verify import require_verified, verify


def test_obstacle_corner_cut_between_samples() -> None:
    # samples every 0.5 s; d1 flies along x + y = 3.2 at z = 1, cutting the corner (4, -1)
    # of the block [4, 6] x [-1, 1] x [0, 3] by 0.2 m between two samples
    m = tiny_mission(sample_period=0.5)
    traj = straight_trajectory(m, {"d1": (0.05, 3.15, 1.0)}, {"d1": (0.6, -0.6, 0.0)})
    v = verify(m, empty_plan(m), traj)
    codes = [d.code for d in v.diagnostics]
    assert not v.satisfied
    assert "MC402" in codes
    msg = next(d.message for d in v.diagnostics if d.code == "MC402")
    assert "between samples" in msg and "`d1`" in msg and "`blk`" in msg
    # the samples themselves are all outside: the STL clause alone would not see it
    assert v.clauses[[c.name for c in v.clauses].index("obs[d1]")].robustness > 0


def test_pair_closer_than_separation() -> None:
    m = tiny_mission(separation=1.0)
    traj = straight_trajectory(
        m, {"d1": (-4.0, 0.0, 6.0), "d2": (10.0, 0.3, 6.0)}, {"d1": (0.5, 0, 0), "d2": (-0.5, 0, 0)}
    )
    v = verify(m, empty_plan(m), traj)
    codes = [d.code for d in v.diagnostics]
    assert "MC405" in codes
    dis = next(c for c in v.clauses if c.name == "dis[d1,d2]")
    assert dis.robustness < 0 and abs(dis.worst_time - 14.0) < 0.06
    with pytest.raises(MissionError) as e:
        require_verified(m, empty_plan(m), traj)
    assert any(d.code == "MC405" for d in e.value.diagnostics)


def test_velocity_above_limit_between_waypoints() -> None:
    # stored waypoint velocities 1.5 m/s (limit 2) but the positions move 3 m per second:
    # the primitive accelerates to 4.3 m/s between waypoints
    m = tiny_mission()
    base = straight_trajectory(m, {}, {})
    n = len(base.drones[0].positions)
    pos = tuple((0.0 + 3.0 * min(k, 3), -4.0, 2.0) for k in range(n))
    vel = tuple((1.5 if k < 3 else 0.0, 0.0, 0.0) for k in range(n))
    d1 = DroneTrajectory("d1", pos, vel)
    traj = Trajectory(m.name, base.period, (d1, base.drones[1]), "test")
    v = verify(m, empty_plan(m), traj)
    mc403 = [d.message for d in v.diagnostics if d.code == "MC403"]
    assert any("velocity x of `d1`" in s for s in mc403)
    assert any("acceleration x of `d1`" in s for s in mc403)
    peak = next(c for c in v.limits if c.drone == "d1" and c.quantity == "velocity_x")
    assert peak.peak > 4.0 and not peak.ok


def test_limits_hold_on_a_gentle_trajectory() -> None:
    m = tiny_mission()
    traj = straight_trajectory(m, {"d1": (0.0, -4.0, 2.0)}, {"d1": (0.1, 0.0, 0.0)})
    v = verify(m, empty_plan(m), traj)
    assert all(c.ok for c in v.limits)
    assert not [d for d in v.diagnostics if d.code == "MC403"]
