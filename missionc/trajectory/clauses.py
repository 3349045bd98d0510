"""The scheduled specification's clauses in the shape the trajectory NLPs carry them.

Input: the lowered, scheduled specification (`missionc.stl.lower.lower_scheduled`) and the
mission's clock. Output: `NlpClauses`, per drone the workspace box (ws[d]: always in the
box), the obstacles it keeps out of (obs[d]: always out of each box), the holds in waypoint
indices (tr[q], rs[d], hm[d]: always[a, b] in a box), the separation radius of every pair
(dis[a,b]) and the requirement clauses (req[...], carried where they are affine).

Every clause of φ reaches the NLPs from here, so a clause is written once, in
`missionc.stl.lower`: a clause of φ whose shape the NLPs cannot carry is a ValueError here,
not a clause silently absent from the optimiser.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from missionc.ir.mission import Box, Timing
from missionc.ir.stl import (
    Always,
    And,
    Clause,
    ClauseKind,
    Distance,
    InBox,
    OutBox,
    Spec,
    StlFormula,
)
from missionc.vehicle.clock import periods_in


@dataclass(frozen=True, slots=True)
class Hold:
    """always[ka·T, kb·T] in(drone, box), from the clause of kind `kind` (tr, rs or hm)."""

    kind: ClauseKind
    region: str
    box: Box
    ka: int
    kb: int


@dataclass(frozen=True, slots=True)
class NlpClauses:
    """What the NLPs constrain, per drone (see the module docstring)."""

    workspace: Mapping[str, Box]
    obstacles: Mapping[str, tuple[OutBox, ...]]
    holds: Mapping[str, tuple[Hold, ...]]
    radii: Mapping[tuple[str, str], float]
    requirements: tuple[Clause, ...]

    def radius(self, a: str, b: str) -> float | None:
        """The separation the pair must keep (dis[a,b]), None when no clause asks for one."""
        r = self.radii.get((a, b))
        return self.radii.get((b, a)) if r is None else r


def _parts(f: StlFormula) -> tuple[StlFormula, ...]:
    return f.children if isinstance(f, And) else (f,)


def _unsupported(clause: Clause) -> ValueError:
    return ValueError(f"clause {clause.name} has a shape the trajectory NLP cannot carry")


def _always_over(clause: Clause, horizon: float) -> tuple[StlFormula, ...]:
    """The conjuncts of `always[0, T_N] body` (ws, obs, dis clauses)."""
    f = clause.formula
    if not isinstance(f, Always) or (f.interval.lo, f.interval.hi) != (0.0, horizon):
        raise _unsupported(clause)
    return _parts(f.child)


def _holds(clause: Clause, timing: Timing) -> list[tuple[str, Hold]]:
    """(drone, hold) of each conjunct `always[a, b] in(d, box)` of a tr, rs or hm clause."""
    out: list[tuple[str, Hold]] = []
    for part in _parts(clause.formula):
        if not isinstance(part, Always) or not isinstance(part.child, InBox):
            raise _unsupported(clause)
        box = part.child
        ka = periods_in(part.interval.lo, timing.period)
        kb = periods_in(part.interval.hi, timing.period)
        out.append((box.drone, Hold(clause.kind, box.region, box.box, ka, kb)))
    return out


def nlp_clauses(spec: Spec, timing: Timing) -> NlpClauses:
    """The clauses of the scheduled `spec` as the NLPs carry them (ValueError when a clause
    of φ has another shape)."""
    if not spec.scheduled:
        raise ValueError("the trajectory NLPs carry the scheduled specification")
    workspace: dict[str, Box] = {}
    obstacles: dict[str, tuple[OutBox, ...]] = {}
    holds: dict[str, list[Hold]] = {}
    radii: dict[tuple[str, str], float] = {}
    requirements: list[Clause] = []
    for clause in spec.clauses:
        if clause.kind is ClauseKind.REQ:
            requirements.append(clause)
        elif clause.kind is ClauseKind.WS:
            (inside,) = _always_over(clause, spec.horizon)
            if not isinstance(inside, InBox):
                raise _unsupported(clause)
            workspace[inside.drone] = inside.box
        elif clause.kind is ClauseKind.OBS:
            outs = _always_over(clause, spec.horizon)
            if not all(isinstance(o, OutBox) for o in outs) or clause.drone is None:
                raise _unsupported(clause)
            obstacles[clause.drone] = tuple(o for o in outs if isinstance(o, OutBox))
        elif clause.kind is ClauseKind.DIS:
            (dist,) = _always_over(clause, spec.horizon)
            if not isinstance(dist, Distance):
                raise _unsupported(clause)
            radii[(dist.drone, dist.other)] = dist.radius
        else:
            for drone, hold in _holds(clause, timing):
                holds.setdefault(drone, []).append(hold)
    return NlpClauses(
        workspace,
        obstacles,
        {d: tuple(h) for d, h in holds.items()},
        radii,
        tuple(requirements),
    )
