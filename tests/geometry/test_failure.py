"""An MC404 names the hold or the leg where the margin falls short."""

from __future__ import annotations

from missionc.ir.mission import ObjectiveKind
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.trajectory.failure import place


def _plan() -> Plan:
    s0 = Sortie("d1", 0, "rs1", "rs2", 0.0, 40.0, 50.0, (Visit("a", 10, 15), Visit("b", 20, 25)), 1)
    s1 = Sortie("d1", 1, "rs2", "rs1", 50.0, 80.0, 80.0, (Visit("c", 60, 65),), 1)
    dp = DronePlan("d1", "rs1", "rs1", (s0, s1))
    return Plan("m", ObjectiveKind.DISTANCE, 0, 0, 0, SolveStatus.OPTIMAL, (dp,), 2, 80)


def test_times_map_to_holds_and_legs() -> None:
    plan = _plan()
    assert place(plan, "d1", 5).what == "the leg from take-off at `rs1` to `a` (0–10 s, sortie 0)"
    assert place(plan, "d1", 5).targets == ("a",)
    assert place(plan, "d1", 12).what == "the hold at `a` (10–15 s, sortie 0)"
    leg = place(plan, "d1", 18)
    assert leg.what == "the leg from `a` to `b` (15–20 s, sortie 0)" and leg.targets == ("a", "b")
    assert place(plan, "d1", 30).what == "the leg from `b` to landing at `rs2` (25–40 s, sortie 0)"
    assert place(plan, "d1", 45).what.startswith("on the ground")
    assert place(plan, "d1", 62).sortie == 1
    assert place(plan, "d2", 3).targets == ()
