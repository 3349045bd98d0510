"""The trajectory stage on small hand-built plans: verified, deterministic, coupled, failing
with MC404 when the plan is impossible."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from trajectory_cases import crossing_mission, simple_plan

from missionc.diagnostics import MissionError
from missionc.ir.mission import Formulation
from missionc.ir.plan import Visit
from missionc.trajectory import TrajectorySettings, optimise, optimise_logged
from missionc.vehicle.primitives import VELOCITY_GAIN, delta
from missionc.verify import verify


def _plan():  # type: ignore[no-untyped-def]
    m = crossing_mission()
    routes = {"d1": [("rs1", ["tr"], "rs1")], "d2": [("rs1", ["tl"], "rs1")]}
    return m, simple_plan(m, routes=routes)


@pytest.fixture(scope="module")
def solved():  # type: ignore[no-untyped-def]
    m, plan = _plan()
    return m, plan, *optimise_logged(m, plan)


def test_optimised_trajectory_verifies(solved) -> None:  # type: ignore[no-untyped-def]
    m, plan, traj, log = solved
    n = round(m.timing.horizon / m.timing.period)
    assert [d.drone for d in traj.drones] == ["d1", "d2", "d3"]
    assert all(len(d.positions) == n + 1 for d in traj.drones)
    # the reserve never leaves its pad
    assert set(traj.drone("d3").positions) == {m.drone("d3").pad}
    for d in traj.drones:  # the stored velocities follow the primitive
        p, v = np.asarray(d.positions), np.asarray(d.velocities)
        np.testing.assert_allclose(v[1:], v[:-1] + VELOCITY_GAIN * delta(p, v, 1.0), atol=1e-6)
    v = verify(m, plan, traj)
    assert v.satisfied, [d.message for d in v.diagnostics]
    assert v.robustness >= m.safety.epsilon
    # the straight legs cross: the single-drone solutions conflict, and d2 is re-solved
    # against d1 held constant
    assert [s.drones for s in log.solutions][:2] == [("d1",), ("d2",)]
    assert len(log.solutions) > 2


def test_deterministic(solved) -> None:  # type: ignore[no-untyped-def]
    m, plan, traj, _ = solved
    assert optimise(m, plan) == traj


def test_joint_formulation_verifies() -> None:
    m, plan = _plan()
    traj, log = optimise_logged(m, plan, TrajectorySettings(decompose=False))
    assert [s.drones for s in log.solutions] == [("d1", "d2")]
    assert verify(m, plan, traj).satisfied


def test_energy_weight_lowers_energy(solved) -> None:  # type: ignore[no-untyped-def]
    m, plan, t0, _ = solved
    assert m.objective.energy_weight == 0.0
    m1 = dataclasses.replace(m, objective=dataclasses.replace(m.objective, energy_weight=0.1))
    from missionc.vehicle.primitives import energy

    def total(traj):  # type: ignore[no-untyped-def]
        return sum(
            energy(np.asarray(d.positions), np.asarray(d.velocities), 1.0) for d in traj.drones
        )

    t1 = optimise(m1, plan)
    assert total(t1) < total(t0)
    assert verify(m1, plan, t1).satisfied


def test_impossible_plan_names_the_target() -> None:
    m, plan = _plan()
    d1 = plan.drone_plan("d1")
    s = d1.sorties[0]
    early = dataclasses.replace(s, visits=(Visit("tr", 2.0, 5.0),))
    bad = dataclasses.replace(
        plan,
        drones=tuple(
            dataclasses.replace(p, sorties=(early,)) if p.drone == "d1" else p for p in plan.drones
        ),
    )
    with pytest.raises(MissionError) as e:
        optimise(m, bad)
    (diag,) = [d for d in e.value.diagnostics if d.code == "MC404"]
    assert "`tr`" in diag.message and "`d1`" in diag.message
    # where (the hold, its times, its sortie) and whose fault (the plan's: 2 s to get there)
    assert "failed at the hold at `tr` (2–5 s, sortie 0)" in diag.message
    assert "the plan is at fault" in diag.message


def test_smooth_formulation_verifies() -> None:
    m, plan = _plan()
    ms = dataclasses.replace(
        m, solver=dataclasses.replace(m.solver, formulation=Formulation.SMOOTH)
    )
    traj = optimise(ms, plan)
    assert traj.formulation == "smooth"
    assert verify(ms, plan, traj).robustness >= m.safety.epsilon


def test_binding_requirement_is_carried() -> None:
    from missionc.ir.mission import Requirement
    from missionc.ir.span import NO_SPAN
    from missionc.syntax.formula_parser import parse_formula

    m, plan = _plan()
    text = "always[0, T] (z(d1) <= 3.15)"  # the target box of d1 reaches 3.3
    f = parse_formula(text, lambda a, b: NO_SPAN, m.timing.horizon)
    mr = dataclasses.replace(m, requirements=(Requirement("low", text, f),))
    traj, log = optimise_logged(mr, plan)
    v = verify(mr, plan, traj)
    assert v.satisfied, [d.message for d in v.diagnostics]
    req = next(c for c in v.clauses if c.name == "req[low]")
    assert req.robustness >= m.safety.epsilon
    # the requirement now limits d1's robustness (below the 0.3 m of the hold box)
    assert log.solutions[0].rho < 0.25
    assert any("requirement `low`" in b for b in log.solutions[0].bottleneck)
