"""Shared test data for the replanning tests: fixtures built once per session."""

from __future__ import annotations

from functools import cache

from missionc.check.mission_file import load_mission
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory

FIXTURE = "fixtures/paper_mockup.yaml"


@cache
def built(path: str = FIXTURE) -> tuple[Mission, Plan, Trajectory]:
    from missionc.assign import assign
    from missionc.trajectory import optimise
    from missionc.verify import require_verified

    m = load_mission(path)
    p = assign(m)
    tr = optimise(m, p)
    require_verified(m, p, tr)
    return m, p, tr
