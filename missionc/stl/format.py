"""Text and canonical JSON forms of the STL IR (for `missionc check --emit-ir stl`).

`format_spec(spec) -> str`: one named clause per line, e.g.
`ws[d1]: always[0, 120] in(d1, workspace)`. `spec_to_json(spec) -> dict`: a canonical tree
(floats rounded to 6 decimals, −0 folded to 0); `dump_spec_json(spec) -> str` serialises it
with sorted keys, so the same spec gives the same bytes.
"""

from __future__ import annotations

import json
from typing import Any

from missionc.ir.formula import ArithOp
from missionc.ir.stl import (
    Always,
    And,
    Bin,
    Compare,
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
    SExpr,
    Sig,
    Spec,
    StlFormula,
    Until,
)

_PREC: dict[type, int] = {Or: 1, And: 2, Until: 3, Not: 4, Always: 4, Eventually: 4}


def _num(v: float) -> str:
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.6g}"


def _itv(i: Interval) -> str:
    return f"[{_num(i.lo)}, {_num(i.hi)}]"


def format_expr(e: SExpr, prec: int = 0) -> str:
    if isinstance(e, Num):
        s = _num(e.value)
        return f"({s})" if e.value < 0 and prec > 0 else s
    if isinstance(e, Sig):
        return f"{e.kind.value}({', '.join(e.drones)})"
    p = 2 if e.op is ArithOp.MUL else 1
    text = f"{format_expr(e.left, p)} {e.op.value} {format_expr(e.right, p + 1)}"
    return f"({text})" if p < prec else text


def format_formula(f: StlFormula, prec: int = 0) -> str:
    """Readable text of an STL IR formula."""
    if isinstance(f, InBox):
        return f"in({f.drone}, {f.region})"
    if isinstance(f, OutBox):
        return f"out({f.drone}, {f.region})"
    if isinstance(f, Distance):
        return f"dist({f.drone}, {f.other}) >= {_num(f.radius)}"
    if isinstance(f, Compare):
        return f"{format_expr(f.left)} {f.op.value} {format_expr(f.right)}"
    if isinstance(f, PayloadCmp):
        return f"payload({f.drone}) {f.op.value} {_num(f.value)}"
    if isinstance(f, PlanEvent):
        return f"{f.kind.value}({f.drone})"
    if isinstance(f, Const):
        return "true" if f.value else "false"
    p = _PREC[type(f)]
    if isinstance(f, And | Or):
        word = " and " if isinstance(f, And) else " or "
        inner = p + 1 if isinstance(f, And) else _PREC[And] + 1  # (a and b) or c, for clarity
        text = word.join(format_formula(c, inner) for c in f.children)
    elif isinstance(f, Not):
        text = f"not {format_formula(f.child, p)}"
    elif isinstance(f, Until):
        text = (
            f"{format_formula(f.left, p + 1)} until{_itv(f.interval)} {format_formula(f.right, p)}"
        )
    else:
        word = "always" if isinstance(f, Always) else "eventually"
        text = f"{word}{_itv(f.interval)} {format_formula(f.child, p)}"
    return f"({text})" if p < prec else text


def format_spec(spec: Spec) -> str:
    """One line per clause: `name: formula`."""
    return "\n".join(f"{c.name}: {format_formula(c.formula)}" for c in spec.clauses) + "\n"


def _r(v: float) -> float:
    out = round(float(v), 6)
    return 0.0 if out == 0 else out


def _expr_json(e: SExpr) -> dict[str, Any]:
    if isinstance(e, Num):
        return {"op": "num", "value": _r(e.value)}
    if isinstance(e, Sig):
        return {"op": "signal", "signal": e.kind.value, "drones": list(e.drones)}
    assert isinstance(e, Bin)
    return {"op": e.op.value, "left": _expr_json(e.left), "right": _expr_json(e.right)}


def formula_to_json(f: StlFormula) -> dict[str, Any]:
    """Canonical JSON tree of a formula."""
    if isinstance(f, InBox | OutBox):
        out: dict[str, Any] = {
            "op": "in_box" if isinstance(f, InBox) else "out_box",
            "drone": f.drone,
            "region": f.region,
            "lo": [_r(x) for x in f.box.lo],
            "hi": [_r(x) for x in f.box.hi],
        }
        if f.solid is not None and not f.solid.aligned:
            out["solid"] = {
                "axes": [[_r(x) for x in a] for a in f.solid.axes],
                "lo": [_r(x) for x in f.solid.lo],
                "hi": [_r(x) for x in f.solid.hi],
            }
        return out
    if isinstance(f, Distance):
        return {"op": "distance", "drones": [f.drone, f.other], "radius": _r(f.radius)}
    if isinstance(f, Compare):
        return {
            "op": "compare",
            "cmp": f.op.value,
            "left": _expr_json(f.left),
            "right": _expr_json(f.right),
        }
    if isinstance(f, PayloadCmp):
        return {"op": "payload", "drone": f.drone, "cmp": f.op.value, "value": _r(f.value)}
    if isinstance(f, PlanEvent):
        return {"op": "event", "drone": f.drone, "event": f.kind.value}
    if isinstance(f, Const):
        return {"op": "const", "value": f.value}
    if isinstance(f, Not):
        return {"op": "not", "child": formula_to_json(f.child)}
    if isinstance(f, And | Or):
        return {
            "op": "and" if isinstance(f, And) else "or",
            "children": [formula_to_json(c) for c in f.children],
        }
    itv = [_r(f.interval.lo), _r(f.interval.hi)]
    if isinstance(f, Until):
        return {
            "op": "until",
            "interval": itv,
            "left": formula_to_json(f.left),
            "right": formula_to_json(f.right),
        }
    word = "always" if isinstance(f, Always) else "eventually"
    return {"op": word, "interval": itv, "child": formula_to_json(f.child)}


def spec_to_json(spec: Spec) -> dict[str, Any]:
    """Canonical JSON form of a spec (clauses in spec order)."""
    return {
        "mission": spec.mission,
        "horizon": _r(spec.horizon),
        "scheduled": spec.scheduled,
        "clauses": [
            {
                "name": c.name,
                "kind": c.kind.value,
                "drone": c.drone,
                "peer": c.peer,
                "target": c.target,
                "span": str(c.span),
                "text": format_formula(c.formula),
                "formula": formula_to_json(c.formula),
            }
            for c in spec.clauses
        ],
    }


def dump_spec_json(spec: Spec) -> str:
    """`spec_to_json` serialised with sorted keys and two-space indentation."""
    return json.dumps(spec_to_json(spec), sort_keys=True, indent=2) + "\n"
