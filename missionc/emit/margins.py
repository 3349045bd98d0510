"""Robustness of the clauses over time, for plotting, from the STL core's exact evaluator.

Input: the lowered spec, Mission, Plan, the fleet's dense samples and the sample indices to
report. Output: per clause of the spec whose formula is `always[a, b] body` (workspace, obstacles,
separation, and `always` requirements), the robustness of `body` at each requested sample —
the clause's instantaneous margin, whose minimum over [a, b] is the clause's robustness —
keyed by a plot-friendly name (`ws[d1]` → `ws_d1`, `dis[d1,d2]` → `dis_d1_d2`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.emit.autopilot import FleetSamples
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import Always, Spec
from missionc.stl.robustness import Evaluator
from missionc.stl.signals import signals_from_plan

FloatArray = NDArray[np.float64]


def field_name(clause: str) -> str:
    """`dis[d1,d2]` → `dis_d1_d2`: a key Foxglove's message paths can address."""
    return re.sub(r"[^A-Za-z0-9_]+", "_", clause).strip("_")


@dataclass(frozen=True, slots=True)
class ClauseMargin:
    name: str
    field: str
    kind: str
    values: FloatArray


def clause_margins(
    spec: Spec, mission: Mission, plan: Plan, fleet: FleetSamples, idx: NDArray[np.int64]
) -> tuple[ClauseMargin, ...]:
    """Margins of every `always` clause of `spec` (φ, the lowered specification) at the
    samples `idx` (sorted, unique)."""
    positions = {d: s.pos for d, s in fleet.drones.items()}
    velocities = {d: s.vel for d, s in fleet.drones.items()}
    ev = Evaluator(signals_from_plan(mission, plan, fleet.times, positions, velocities))
    out: list[ClauseMargin] = []
    seen: set[str] = set()
    for clause in spec.clauses:
        if not isinstance(clause.formula, Always):
            continue
        name = field_name(clause.name)
        if name in seen:  # two clause names that differ only in punctuation
            name = f"{name}_{len(seen)}"
        seen.add(name)
        values = np.asarray(ev.at(clause.formula.child, idx), dtype=np.float64)
        out.append(ClauseMargin(clause.name, name, clause.kind.value, values))
    return tuple(out)
