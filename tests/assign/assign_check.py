"""Meaning checks of a Plan against its Mission (shared by the assignment tests)."""

from __future__ import annotations

import math

from missionc.ir.mission import Mission
from missionc.ir.plan import Plan


def _multiple(x: float, period: float) -> bool:
    return abs(x / period - round(x / period)) < 1e-9


def check_plan(mission: Mission, plan: Plan) -> None:
    """Every target once, capacity, station chaining, homes, timing on the period grid."""
    period = mission.timing.period
    stations = {s.name for s in mission.stations}
    homes = {h.name for h in mission.homes}
    seen: list[str] = []
    assert [p.drone for p in plan.drones] == [d.name for d in mission.drones]
    for dp in plan.drones:
        drone = mission.drone(dp.drone)
        where = drone.start
        t = 0.0
        for k, s in enumerate(dp.sorties):
            assert s.index == k
            assert s.start_station == where, f"{dp.drone}#{k} does not chain"
            assert s.start_station in stations
            last = k == len(dp.sorties) - 1
            assert s.end_station in stations or (last and s.end_station in homes)
            assert len(s.visits) <= drone.capacity
            assert s.takeoff >= t - 1e-9
            for x in (s.takeoff, s.land, s.refill_end, *[v.start for v in s.visits]):
                assert _multiple(x, period)
            for v in s.visits:
                assert v.end - v.start >= mission.timing.t_install - 1e-9
                seen.append(v.target)
            if not last:
                assert s.refill_end - s.land >= mission.timing.t_refill - 1e-9
            where, t = s.end_station, s.refill_end
        assert where == drone.home, f"{dp.drone} ends at {where}, not at its home"
        assert dp.finish <= mission.timing.horizon + 1e-9
    assert sorted(seen) == sorted(t.name for t in mission.targets)
    assert math.isclose(plan.makespan, max((p.finish for p in plan.drones), default=0.0))
    assert plan.bound <= plan.objective + 1e-6
