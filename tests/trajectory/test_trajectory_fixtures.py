"""End to end on the fixtures: loader → assignment → trajectory → verifier."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from missionc.assign import assign
from missionc.check.mission_file import load_mission
from missionc.stl.lower import lower
from missionc.stl.robustness import evaluate
from missionc.trajectory import optimise
from missionc.verify import require_verified, trajectory_signals, verify

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def _check(name: str) -> None:
    m = load_mission(FIXTURES / f"{name}.yaml")
    plan = assign(m)
    traj = optimise(m, plan)
    assert {d.drone for d in traj.drones} == {d.name for d in m.drones}
    v = require_verified(m, plan, traj)
    assert v.satisfied and v.robustness >= m.safety.epsilon
    # the verdict's robustness is the STL core's exact evaluator on the same samples
    exact = evaluate(lower(m), trajectory_signals(m, plan, traj))
    assert v.robustness == exact.robustness
    assert [c.robustness for c in v.clauses] == [c.robustness for c in exact.clauses]
    assert all(c.ok for c in v.limits)


def test_paper_mockup_end_to_end() -> None:
    _check("paper_mockup")


@pytest.mark.slow
@pytest.mark.skipif(
    not os.environ.get("MISSIONC_SLOW"), reason="line_1span takes minutes (MISSIONC_SLOW=1)"
)
def test_line_1span_end_to_end() -> None:
    _check("line_1span")


def test_shortened_hold_is_rejected() -> None:
    # optimise for the plan, then verify against a plan whose first release comes 1 s later:
    # the target is then held for less than T_ins before the release
    import dataclasses

    m = load_mission(FIXTURES / "paper_mockup.yaml")
    plan = assign(m)
    traj = optimise(m, plan)
    dp = plan.drones[0]
    s0 = dp.sorties[0]
    v0 = s0.visits[0]
    late = dataclasses.replace(v0, start=v0.start + 1.0, end=v0.end + 1.0)
    s_late = dataclasses.replace(s0, visits=(late, *s0.visits[1:]))
    plan_late = dataclasses.replace(
        plan,
        drones=(dataclasses.replace(dp, sorties=(s_late, *dp.sorties[1:])), *plan.drones[1:]),
    )
    v = verify(m, plan_late, traj)
    assert not v.satisfied
    msgs = [d.message for d in v.diagnostics if d.code == "MC401"]
    assert any(f"tr[{v0.target}]" in s for s in msgs)
