"""An assignment out of time has no plan: it never returns trips that leave targets uncovered.

Seen on generated missions whose makespan solve used up its time limit: the joint master got
no column, its MIP dropped the empty covering rows and returned "no trips, objective 0" as a
plan, and the build failed verification on every target (MC401).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from missionc.assign.columns import Layout, with_ferries
from missionc.assign.master import build_mip, solve_master, solve_mip
from missionc.assign.solve import layout
from missionc.assign.trips import TripPool, geometry, trip_pool
from missionc.check.mission_file import load_mission
from missionc.ir.mission import Mission

DATA = Path(__file__).resolve().parent / "data" / "short_climb.yaml"


def _layout() -> tuple[Mission, TripPool, Layout]:
    mission = load_mission(DATA)
    geo = geometry(mission)
    pool = with_ferries(trip_pool(mission, geo), geo)
    return mission, pool, layout(mission, geo, pool, reserves=False)


def test_mip_without_columns_is_infeasible() -> None:
    _, _, lay = _layout()
    status, chosen, obj, _ = solve_mip(lay, build_mip(lay, []), float("inf"), 1e-4)
    assert status == "infeasible" and not chosen and not np.isfinite(obj)


def test_master_out_of_time_covers_every_target_or_finds_nothing() -> None:
    mission, pool, lay = _layout()
    res = solve_master(lay, 0.0, 1e-4)
    covered = sorted(int(j) for per in res.chosen for r in per for j in pool.targets[r] if j >= 0)
    if np.isfinite(res.objective):
        assert covered == list(range(len(mission.targets)))
    else:
        assert res.status in ("no_solution", "infeasible")
