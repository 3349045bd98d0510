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

The work is split into parts that read one drone each (the clauses of that drone alone, its
safety checks) and one part for the rest (the clauses of several drones, the separation of
the pairs); with `Workers` of several jobs the parts run in worker processes, each on the
signals of the drones it reads. The verdict is assembled in a fixed order (clauses in the
order of φ; safety findings drone by drone, then the pairs), so it does not depend on the
number of jobs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import Clause, Spec
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import ClauseResult, Verdict
from missionc.stl.lower import lower
from missionc.stl.robustness import Evaluator, SpecResult, evaluate_clause
from missionc.stl.signals import Signals, signals_from_plan
from missionc.vehicle.primitives import sample
from missionc.verify.clearance import clearances
from missionc.verify.limits import check_limits
from missionc.verify.safety import check_safety, check_separation
from missionc.workers import SERIAL, Workers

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


def formula_drones(value: object) -> frozenset[str]:
    """The drones a clause's formula reads (every `drone`, `other` and `drones` in it)."""
    out: set[str] = set()
    stack = [value]
    while stack:
        v = stack.pop()
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            for f in dataclasses.fields(v):
                x = getattr(v, f.name)
                if f.name in ("drone", "other") and isinstance(x, str):
                    out.add(x)
                elif f.name == "drones" and isinstance(x, tuple):
                    out.update(d for d in x if isinstance(d, str))
                else:
                    stack.append(x)
        elif isinstance(v, tuple | list):
            stack.extend(v)
    return frozenset(out)


@dataclass(frozen=True, slots=True)
class _Part:
    """A part of the verification: `clauses` on the signals of `drones`; the safety of the
    one drone (`pairs` False) or the separation of every pair (`pairs` True)."""

    mission: Mission
    signals: Signals
    clauses: tuple[Clause, ...]
    pairs: bool


def _run_part(part: _Part) -> tuple[tuple[ClauseResult, ...], list[Diagnostic]]:
    ev = Evaluator(part.signals)
    results = tuple(evaluate_clause(c, ev) for c in part.clauses)
    s = part.signals
    if part.pairs:
        return results, check_separation(part.mission, s.times, s.positions)
    return results, check_safety(part.mission, s.times, s.positions)


def _restricted(signals: Signals, drones: frozenset[str]) -> Signals:
    def keep(m: Mapping[str, FloatArray]) -> dict[str, FloatArray]:
        return {d: v for d, v in m.items() if d in drones}

    return dataclasses.replace(
        signals,
        positions=keep(signals.positions),
        velocities=keep(signals.velocities),
        payload=keep(signals.payload),
        finish={d: t for d, t in signals.finish.items() if d in drones},
    )


def _parts(mission: Mission, spec: Spec, signals: Signals) -> list[_Part]:
    """One part per drone (its clauses alone and its safety), then the rest (see above)."""
    names = sorted(signals.positions)
    mine: dict[str, list[Clause]] = {d: [] for d in names}
    rest: list[Clause] = []
    for c in spec.clauses:
        drones = formula_drones(c.formula)
        (mine[next(iter(drones))] if len(drones) == 1 and drones <= mine.keys() else rest).append(c)
    parts = [
        _Part(mission, _restricted(signals, frozenset((d,))), tuple(mine[d]), False) for d in names
    ]
    needed = frozenset(d for c in rest for d in formula_drones(c.formula)) | set(names)
    parts.append(_Part(mission, _restricted(signals, needed), tuple(rest), True))
    return parts


def evaluate_parts(
    mission: Mission, spec: Spec, signals: Signals, workers: Workers = SERIAL
) -> tuple[SpecResult, list[Diagnostic]]:
    """Exact robustness of every clause of `spec` and the safety findings, part by part in
    `workers`, assembled in the order of `spec` and drone by drone."""
    done = workers.map(_run_part, _parts(mission, spec, signals))
    by_name = {r.name: r for results, _ in done for r in results}
    results = tuple(by_name[c.name] for c in spec.clauses)
    safety = [d for _, diags in done for d in diags]
    if not results:
        return SpecResult(float("inf"), (), None), safety
    worst = min(results, key=lambda r: r.robustness)
    return SpecResult(worst.robustness, results, worst.name), safety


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
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    spec: Spec | None = None,
    workers: Workers = SERIAL,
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
    result, safety = evaluate_parts(mission, spec, signals, workers)
    diags = _clause_diagnostics(mission, spec, result)
    diags += safety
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
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    spec: Spec | None = None,
    workers: Workers = SERIAL,
) -> Verdict:
    """Mission + Plan + Trajectory (+ φ) → Verdict (satisfied, robustness, per-clause
    results, limit checks, diagnostics)."""
    return check(mission, plan, trajectory, spec, workers)


def require_verified(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    spec: Spec | None = None,
    workers: Workers = SERIAL,
) -> Verdict:
    """The verdict when satisfied; otherwise raises MissionError with its MC4xx diagnostics."""
    verdict = check(mission, plan, trajectory, spec, workers)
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
