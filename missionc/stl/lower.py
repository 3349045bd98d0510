"""Lowering: Mission IR → STL IR (the paper's φ, eq. 1–2), optionally specialised by a Plan.

`lower(mission) -> Spec` is φ itself; `lower_scheduled(mission, plan) -> Spec` is φ with the
eventually over targets fixed by the plan's schedule (what the trajectory stage optimises; on
the plan's payload signal it implies φ). Clause names: ws[d], obs[d], dis[d1,d2], tr[q],
rs[d], hm[d], req[name]; drones, pairs and targets in mission order.
"""

from __future__ import annotations

from itertools import combinations

from missionc.ir import formula as fa
from missionc.ir.formula import CmpOp, SignalKind
from missionc.ir.mission import Box, Drone, Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import (
    Always,
    And,
    Bin,
    Clause,
    ClauseKind,
    Const,
    Distance,
    Eventually,
    InBox,
    Interval,
    Not,
    Num,
    Or,
    OutBox,
    PayloadCmp,
    PlanEvent,
    PlanEventKind,
    SExpr,
    Sig,
    Spec,
    StlFormula,
    Until,
)
from missionc.ir.stl import Compare as SCompare
from missionc.syntax.formula_parser import const_value

_FLIP = {CmpOp.LT: CmpOp.GT, CmpOp.LE: CmpOp.GE, CmpOp.GT: CmpOp.LT, CmpOp.GE: CmpOp.LE}


def _always(lo: float, hi: float, child: StlFormula) -> Always:
    return Always(Interval(lo, hi), child)


def _safety(mission: Mission) -> list[Clause]:
    """ws, obs and dis: always over [0, T_N] for every drone (and pair)."""
    t_n = mission.timing.horizon
    out: list[Clause] = []
    for d in mission.drones:
        out.append(
            Clause(
                f"ws[{d.name}]",
                _always(0.0, t_n, InBox(d.name, mission.workspace, "workspace")),
                ClauseKind.WS,
                drone=d.name,
                span=d.span,
            )
        )
        if mission.obstacles:
            avoid = tuple(OutBox(d.name, o.box, o.name, o.shape) for o in mission.obstacles)
            body: StlFormula = avoid[0] if len(avoid) == 1 else And(avoid)
            out.append(
                Clause(
                    f"obs[{d.name}]",
                    _always(0.0, t_n, body),
                    ClauseKind.OBS,
                    drone=d.name,
                    span=d.span,
                )
            )
    gamma = mission.safety.separation
    for a, b in combinations(mission.drones, 2):
        out.append(
            Clause(
                f"dis[{a.name},{b.name}]",
                _always(0.0, t_n, Distance(a.name, b.name, gamma)),
                ClauseKind.DIS,
                drone=a.name,
                peer=b.name,
                span=a.span,
            )
        )
    return out


def _station_hold(mission: Mission, d: Drone) -> StlFormula:
    """OR over stations of always[0, T_rs] in(d, station)."""
    t_rs = mission.timing.t_refill
    holds = tuple(_always(0.0, t_rs, InBox(d.name, s.box, s.name)) for s in mission.stations)
    return holds[0] if len(holds) == 1 else Or(holds)


def _home(mission: Mission, d: Drone) -> tuple[Box, str]:
    return mission.home_box(d), d.home


def lower(mission: Mission) -> Spec:
    """φ of the mission (paper eq. 1–2) plus the user requirements.

    tr[q] = eventually[0, T_N − T_ins] OR_d (always[0, T_ins](payload(d) > 0 ∧ in(d, q))
            ∧ eventually[T_ins, T_ins] install(d));
    rs[d] = always[0, T_N − T_rs](eventually[T_rs, T_rs] refill(d) ⟹ OR_s always[0, T_rs]
            in(d, s)) ∧ always[0, T_N] payload(d) ≥ 0;
    hm[d] = always[0, T_N](done(d) ⟹ in(d, home(d)))."""
    timing = mission.timing
    t_n, t_ins, t_rs = timing.horizon, timing.t_install, timing.t_refill
    clauses = _safety(mission)
    for q in mission.targets:
        options: list[StlFormula] = []
        for d in mission.drones:
            hold = _always(
                0.0, t_ins, And((PayloadCmp(d.name, CmpOp.GT, 0.0), InBox(d.name, q.box, q.name)))
            )
            drop = Eventually(Interval(t_ins, t_ins), PlanEvent(d.name, PlanEventKind.INSTALL))
            options.append(And((hold, drop)))
        body = options[0] if len(options) == 1 else Or(tuple(options))
        clauses.append(
            Clause(
                f"tr[{q.name}]",
                Eventually(Interval(0.0, max(t_n - t_ins, 0.0)), body),
                ClauseKind.TR,
                target=q.name,
                span=q.span,
            )
        )
    for d in mission.drones:
        parts: list[StlFormula] = []
        if mission.stations and t_n >= t_rs:
            refill = Eventually(Interval(t_rs, t_rs), PlanEvent(d.name, PlanEventKind.REFILL))
            parts.append(_always(0.0, t_n - t_rs, Or((Not(refill), _station_hold(mission, d)))))
        parts.append(_always(0.0, t_n, PayloadCmp(d.name, CmpOp.GE, 0.0)))
        clauses.append(
            Clause(
                f"rs[{d.name}]",
                parts[0] if len(parts) == 1 else And(tuple(parts)),
                ClauseKind.RS,
                drone=d.name,
                span=d.span,
            )
        )
    for d in mission.drones:
        box, name = _home(mission, d)
        done = PlanEvent(d.name, PlanEventKind.DONE)
        clauses.append(
            Clause(
                f"hm[{d.name}]",
                _always(0.0, t_n, Or((Not(done), InBox(d.name, box, name)))),
                ClauseKind.HM,
                drone=d.name,
                span=d.span,
            )
        )
    clauses.extend(_requirements(mission))
    return Spec(mission.name, t_n, tuple(clauses))


def lower_scheduled(mission: Mission, plan: Plan) -> Spec:
    """φ specialised by the plan: tr[q] = always[start, end] in(d, q) for the visit of q;
    rs[d] = AND over refills of always[land, refill_end] in(d, end station); hm[d] =
    always[finish, T_N] in(d, home). Only spatial predicates remain (the payload is fixed by
    the plan). Raises ValueError when the plan does not visit every target exactly once."""
    t_n = mission.timing.horizon
    clauses = _safety(mission)
    visits: dict[str, tuple[str, float, float]] = {}
    for drone, _, v in plan.visits():
        if v.target in visits:
            raise ValueError(f"target {v.target} is visited twice by the plan")
        visits[v.target] = (drone, v.start, v.end)
    for q in mission.targets:
        if q.name not in visits:
            raise ValueError(f"the plan does not visit target {q.name}")
        drone, start, end = visits[q.name]
        clauses.append(
            Clause(
                f"tr[{q.name}]",
                _always(start, end, InBox(drone, q.box, q.name)),
                ClauseKind.TR,
                drone=drone,
                target=q.name,
                span=q.span,
            )
        )
    for d in mission.drones:
        plans = [p for p in plan.drones if p.drone == d.name]
        sorties = sorted(plans[0].sorties, key=lambda s: s.index) if plans else []
        holds: list[StlFormula] = []
        for i, s in enumerate(sorties):
            if i + 1 < len(sorties):
                st = mission.station(s.end_station)
                holds.append(_always(s.land, s.refill_end, InBox(d.name, st.box, st.name)))
        if holds:
            clauses.append(
                Clause(
                    f"rs[{d.name}]",
                    holds[0] if len(holds) == 1 else And(tuple(holds)),
                    ClauseKind.RS,
                    drone=d.name,
                    span=d.span,
                )
            )
    for d in mission.drones:
        box, name = _home(mission, d)
        finish = min(max((p.finish for p in plan.drones if p.drone == d.name), default=0.0), t_n)
        clauses.append(
            Clause(
                f"hm[{d.name}]",
                _always(finish, t_n, InBox(d.name, box, name)),
                ClauseKind.HM,
                drone=d.name,
                span=d.span,
            )
        )
    clauses.extend(_requirements(mission))
    return Spec(mission.name, t_n, tuple(clauses), scheduled=True)


# --------------------------------------------------------------------- user requirements


def _requirements(mission: Mission) -> list[Clause]:
    return [
        Clause(f"req[{r.name}]", lower_formula(mission, r.formula), ClauseKind.REQ, span=r.span)
        for r in mission.requirements
    ]


def _sexpr(e: fa.Expr) -> SExpr:
    if isinstance(e, fa.Const):
        return Num(e.value)
    if isinstance(e, fa.Signal):
        return Sig(e.kind, e.drones)
    return Bin(e.op, _sexpr(e.left), _sexpr(e.right))


def _region(mission: Mission, name: str) -> Box:
    if name == "workspace":
        return mission.workspace
    box = mission.region_box(name)
    if box is None:
        raise ValueError(f"unknown region {name}")
    return box


def _interval(i: fa.TimeInterval) -> Interval:
    return Interval(i.lo, i.hi)


def lower_formula(mission: Mission, f: fa.Formula) -> StlFormula:
    """A checked user formula (AST) → STL IR (`implies` becomes ¬a ∨ b)."""
    if isinstance(f, fa.BoolConst):
        return Const(f.value)
    if isinstance(f, fa.InRegion):
        shape = next((o.shape for o in mission.obstacles if o.name == f.region), None)
        return InBox(f.drone, _region(mission, f.region), f.region, shape)
    if isinstance(f, fa.Compare):
        for side, other, op in ((f.left, f.right, f.op), (f.right, f.left, _FLIP[f.op])):
            if isinstance(side, fa.Signal) and side.kind is SignalKind.PAYLOAD:
                value = const_value(other)
                if value is None:
                    raise ValueError("payload must be compared with a number")
                return PayloadCmp(side.drones[0], op, value)
        return SCompare(f.op, _sexpr(f.left), _sexpr(f.right))
    if isinstance(f, fa.Not):
        return Not(lower_formula(mission, f.child))
    if isinstance(f, fa.And):
        return And(tuple(lower_formula(mission, c) for c in f.children))
    if isinstance(f, fa.Or):
        return Or(tuple(lower_formula(mission, c) for c in f.children))
    if isinstance(f, fa.Implies):
        return Or((Not(lower_formula(mission, f.left)), lower_formula(mission, f.right)))
    if isinstance(f, fa.Always):
        return Always(_interval(f.interval), lower_formula(mission, f.child))
    if isinstance(f, fa.Eventually):
        return Eventually(_interval(f.interval), lower_formula(mission, f.child))
    return Until(
        _interval(f.interval), lower_formula(mission, f.left), lower_formula(mission, f.right)
    )
