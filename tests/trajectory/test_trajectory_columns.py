"""The trajectory plans what the autopilot flies: vertical take-off and landing columns, and
margins for the straight legs of the reduced waypoints (Γ + 2·tol, obstacles + tol)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from trajectory_cases import crossing_mission, simple_plan

from missionc.ir.mission import Firmware, Mission
from missionc.ir.plan import Plan
from missionc.ir.solid import outside_margin
from missionc.trajectory import optimise
from missionc.vehicle.autopilot_path import LAND_FLARE, column_half_width
from missionc.vehicle.firmware import profile_for
from missionc.vehicle.primitives import sample
from missionc.verify import verify

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def _case(firmware: Firmware) -> tuple[Mission, Plan]:
    m = crossing_mission()
    m = dataclasses.replace(m, export=dataclasses.replace(m.export, firmware=firmware))
    routes = {"d1": [("rs1", ["tr"], "rs1")], "d2": [("rs1", ["tl"], "rs1")]}
    return m, simple_plan(m, routes=routes)


@pytest.mark.parametrize("firmware", [Firmware.ARDUPILOT, Firmware.PX4])
def test_takeoff_and_landing_columns_hold(firmware: Firmware) -> None:
    m, plan = _case(firmware)
    traj = optimise(m, plan)
    v = verify(m, plan, traj)
    assert v.satisfied, [d.message for d in v.diagnostics]
    climb = profile_for(firmware).min_takeoff_climb
    w = column_half_width(m)
    tol = m.export.path_tolerance
    dense = {}
    for dp in plan.drones:
        _t, pos, _v, _a = sample(traj.drone(dp.drone), m.timing.period, m.timing.sample_period)
        dense[dp.drone] = pos
        for s in dp.sorties:
            i0 = round(s.takeoff / m.timing.sample_period)
            i1 = round(s.visits[0].start / m.timing.sample_period)
            start = pos[i0]
            seg = pos[i0 : i1 + 1]
            high = np.flatnonzero(seg[:, 2] >= start[2] + climb)
            # the drone reaches the firmware's take-off height before the first target...
            assert high.size
            # ...and until then (z below that height) it stays over its take-off spot
            climbing = seg[: high[0] + 1]
            off = np.max(np.abs(climbing[:, :2] - start[None, :2]), axis=1)
            assert off.max() <= w + 1e-6, (dp.drone, off.max())
            j0 = round(s.visits[-1].end / m.timing.sample_period)
            j1 = round(s.land / m.timing.sample_period)
            land = pos[j1]
            seg = pos[j0 : j1 + 1]
            above = np.flatnonzero(seg[:, 2] >= land[2] + LAND_FLARE)
            assert above.size
            # the last LAND_FLARE metres of the descent are vertical over the landing point
            off = np.linalg.norm(seg[above[-1] :, :2] - land[None, :2], axis=1)
            assert off.max() <= tol, (dp.drone, off.max())
    # the margins leave room for the autopilot's straight legs
    gap = np.linalg.norm(dense["d1"] - dense["d2"], axis=1).min()
    assert gap >= m.safety.separation + 2 * tol + m.safety.epsilon - 1e-4
    for p in dense.values():
        clear = outside_margin(m.obstacles[0].solid, p).min()
        assert clear >= tol + m.safety.epsilon - 1e-4


@pytest.mark.parametrize("firmware", ["ardupilot", "px4"])
def test_line_1span_builds(firmware: str, tmp_path: Path) -> None:
    from missionc.api import build

    text = (FIXTURES / "line_1span.yaml").read_text()
    src = tmp_path / "line_1span.yaml"
    src.write_text(text.replace("firmware: px4", f"firmware: {firmware}"))
    result = build(src, tmp_path / "out")
    assert result.verdict is not None and result.verdict.satisfied
    assert (result.folder / "manifest.json").exists()
