"""`reassign` with per-drone ready times: one solve over the whole horizon places work that
the former prefix method (every drone of a set planned with the horizon left to the latest
one) could not."""

from __future__ import annotations

import dataclasses

import pytest

from missionc.assign import assign
from missionc.assign.trips import geometry
from missionc.diagnostics import MissionError
from missionc.ir.mission import (
    Box,
    Drone,
    Mission,
    Objective,
    ObjectiveKind,
    Origin,
    Safety,
    Station,
    Target,
    Timing,
)
from missionc.replan.reassign import Candidate, reassign, sub_mission

PAD_E, PAD_L = (-1.0, -7.0, 0.5), (1.0, -7.0, 0.5)


def _mission(horizon: float) -> Mission:
    rs1 = Station("rs1", Box((-2.0, -9.0, 0.0), (2.0, -5.0, 1.0)))
    targets = tuple(
        Target(f"t{k}", Box((x - 0.3, -0.3, 9.7), (x + 0.3, 0.3, 10.3)), line_index=k)
        for k, x in enumerate((-2.0, 0.0, 2.0))
    )
    drones = tuple(
        Drone(n, "rs1", "rs1", 1, (2.0, 2.0, 1.0), (1.0, 1.0, 1.0), pad)
        for n, pad in (("e", PAD_E), ("l", PAD_L))
    )
    return Mission(
        name="ready",
        source_file="<test>",
        source_sha256="0" * 64,
        origin=Origin(0.0, 0.0, 0.0),
        workspace=Box((-20.0, -20.0, 0.0), (20.0, 20.0, 20.0)),
        obstacles=(),
        stations=(rs1,),
        homes=(),
        targets=targets,
        drones=drones,
        timing=Timing(horizon, 3.0, 5.0),
        safety=Safety(1.0, 0.05),
        objective=Objective(kind=ObjectiveKind.MAKESPAN),
    )


def test_early_drone_uses_the_whole_horizon() -> None:
    # one sortie per target (capacity 1) of at most tau periods: with H = 2 tau + R, the
    # early drone e can fly two and the late drone l, ready at H - tau, one
    geo = geometry(_mission(1000.0))
    tau = max(
        int(geo.t_st[d][0, j]) + geo.install + int(geo.t_tn[d][j, 0])
        for d in range(2)
        for j in range(3)
    )
    horizon = float(2 * tau + geo.refill)
    ready_l = horizon - tau
    m = _mission(horizon)
    cands = [Candidate("e", "rs1", PAD_E, 0.0), Candidate("l", "rs1", PAD_L, ready_l)]
    targets = [t.name for t in m.targets]
    r = reassign(m, targets, cands, time_limit=10.0)
    assert r.complete and r.solves == 1
    assert r.finish <= horizon
    late = r.of("l")
    assert late and late[0].takeoff >= ready_l
    assert sorted(v.target for _, ss in r.sorties for s in ss for v in s.visits) == targets
    # the former method: e alone over the whole horizon, or both with the horizon left to l
    with pytest.raises(MissionError):
        assign(sub_mission(m, targets, cands[:1], horizon))
    both = sub_mission(m, targets, cands, horizon - ready_l)
    both = dataclasses.replace(
        both, drones=tuple(dataclasses.replace(d, available_from=0.0) for d in both.drones)
    )
    with pytest.raises(MissionError):
        assign(both)


def test_partial_share_with_ready_times() -> None:
    """When even the whole fleet cannot place every target, the largest leading share that
    fits is returned (MC601's best partial plan)."""
    geo = geometry(_mission(1000.0))
    tau = max(
        int(geo.t_st[d][0, j]) + geo.install + int(geo.t_tn[d][j, 0])
        for d in range(2)
        for j in range(3)
    )
    horizon = float(2 * tau + geo.refill)
    m = _mission(horizon)
    cands = [Candidate("e", "rs1", PAD_E, 0.0), Candidate("l", "rs1", PAD_L, horizon - 1.0)]
    targets = [t.name for t in m.targets]
    r = reassign(m, targets, cands, time_limit=10.0)
    assert r.placed == ("t0", "t1") and r.unplaced == ("t2",)
    assert not r.of("l") and len(r.of("e")) == 2
    assert not reassign(m, targets, cands, time_limit=10.0, partial=False).placed


def test_idle_candidate_away_from_home_stays_there() -> None:
    """A candidate standing at another station than its home and not needed gets no sortie
    (not even a ferry home), and the others finish as early as without it."""
    base = _mission(120.0)
    rs2 = Station("rs2", Box((28.0, -9.0, 0.0), (32.0, -5.0, 1.0)))
    m = dataclasses.replace(base, stations=(*base.stations, rs2), targets=base.targets[:1])
    far = Candidate("l", "rs2", (30.0, -7.0, 0.5), 20.0)
    r = reassign(m, ["t0"], [Candidate("e", "rs1", PAD_E, 0.0), far], time_limit=10.0)
    assert r.complete and not r.of("l")
    alone = reassign(m, ["t0"], [Candidate("e", "rs1", PAD_E, 0.0)], time_limit=10.0)
    assert r.finish == alone.finish == alone.of("e")[-1].land
    assert r.solves == 2 and alone.solves == 1
