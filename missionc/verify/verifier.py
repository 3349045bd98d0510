"""The verifier: Mission + Plan + Trajectory → Verdict.

1. Samples every drone's primitives at T_s (`missionc.vehicle.primitives.sample`).
2. Exact robustness of φ = `lower(mission)` (the pipeline's lowered spec; not the
   schedule-specialised one, so the verdict does not depend on how the schedule was fixed)
   on those samples with the plan's payload,
   per clause with its worst time and drone (`missionc.stl.robustness.evaluate`).
3. Safety between samples (`check_safety`): obstacle slab test, closest approach of pairs.
4. Velocity and acceleration limits on the continuous profile (`check_limits`).
5. The closest approach to each kind of obstacle (`clearances`: conductors apart from wires).

Findings become diagnostics: MC401 (a clause below ε), MC402, MC405, MC406 (between samples),
MC403 (limits). `require_verified` raises them as MissionError.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import Spec
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import Verdict
from missionc.stl.lower import lower
from missionc.stl.robustness import SpecResult, evaluate
from missionc.stl.signals import Signals, signals_from_plan
from missionc.vehicle.primitives import sample
from missionc.verify.clearance import clearances
from missionc.verify.limits import check_limits
from missionc.verify.safety import check_safety

FloatArray = NDArray[np.float64]


def trajectory_signals(mission: Mission, plan: Plan, trajectory: Trajectory) -> Signals:
    """Dense samples at T_s of every drone (positions and velocities of the primitives), with
    the plan's payload and finish times."""
    ts = mission.timing.sample_period
    times: FloatArray | None = None
    pos: dict[str, FloatArray] = {}
    vel: dict[str, FloatArray] = {}
    for d in trajectory.drones:
        t, p, v, _ = sample(d, trajectory.period, ts)
        times = t if times is None else times
        pos[d.drone], vel[d.drone] = p, v
    if times is None:
        times = np.zeros(1)
    return signals_from_plan(mission, plan, times, pos, vel)


def _clause_diagnostics(mission: Mission, spec: Spec, result: SpecResult) -> list[Diagnostic]:
    eps = mission.safety.epsilon
    out = []
    for c in result.clauses:
        if c.robustness >= eps:
            continue
        clause = spec.clause(c.name)
        state = "violated" if c.robustness < 0 else f"holds with less than the margin ε = {eps:g}"
        who = f" by `{c.drone}`" if c.drone else ""
        value = (
            "−inf (a discrete condition fails)"
            if c.robustness == -np.inf
            else f"{c.robustness:.3f}"
        )
        out.append(
            Diagnostic(
                "MC401",
                f"clause {c.name} {state}{who}: robustness {value} at t = {c.worst_time:.2f} s",
                clause.span,
                hint="see `missionc explain MC401`; the clause names the drone, target or pair",
            )
        )
    return out


def check(
    mission: Mission, plan: Plan, trajectory: Trajectory, spec: Spec | None = None
) -> Verdict:
    """The verdict with every finding in `Verdict.diagnostics` (see the module docstring);
    `spec` is φ = `lower(mission)` (the pipeline's lowered spec; lowered here when absent)."""
    if trajectory.period != mission.timing.period:
        raise ValueError("the trajectory's period differs from the mission's")
    missing = {d.name for d in mission.drones} - {d.drone for d in trajectory.drones}
    if missing:
        raise ValueError(f"the trajectory has no waypoints for {sorted(missing)}")
    signals = trajectory_signals(mission, plan, trajectory)
    spec = spec if spec is not None else lower(mission)
    result = evaluate(spec, signals)
    diags = _clause_diagnostics(mission, spec, result)
    diags += check_safety(mission, signals.times, signals.positions)
    limits, limit_diags = check_limits(mission, trajectory)
    diags += limit_diags
    eps = mission.safety.epsilon
    return Verdict(
        satisfied=result.robustness >= eps and not diags,
        robustness=float(result.robustness),
        epsilon=eps,
        sample_period=signals.sample_period,
        clauses=result.clauses,
        limits=tuple(limits),
        diagnostics=tuple(diags),
        clearances=clearances(mission, signals.times, signals.positions),
    )


def verify(
    mission: Mission, plan: Plan, trajectory: Trajectory, spec: Spec | None = None
) -> Verdict:
    """Mission + Plan + Trajectory (+ φ) → Verdict (satisfied, robustness, per-clause
    results, limit checks, diagnostics)."""
    return check(mission, plan, trajectory, spec)


def require_verified(
    mission: Mission, plan: Plan, trajectory: Trajectory, spec: Spec | None = None
) -> Verdict:
    """The verdict when satisfied; otherwise raises MissionError with its MC4xx diagnostics."""
    verdict = check(mission, plan, trajectory, spec)
    if not verdict.satisfied:
        raise MissionError(
            verdict.diagnostics
            or (
                Diagnostic(
                    "MC401",
                    f"robustness {verdict.robustness:.3f} is below ε = {verdict.epsilon:g}",
                    mission.span,
                ),
            )
        )
    return verdict
