"""Lowering of the fixtures and of user requirements; text and JSON forms are stable."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import stl_cases as sc

from missionc.check.mission_file import load_mission
from missionc.ir import stl
from missionc.ir.formula import CmpOp
from missionc.ir.plan import DronePlan
from missionc.ir.span import Span
from missionc.stl.format import dump_spec_json, format_formula, format_spec, spec_to_json
from missionc.stl.lower import lower, lower_formula, lower_scheduled
from missionc.stl.robustness import Evaluator, evaluate, evaluate_clause
from missionc.stl.signals import signals_from_plan
from missionc.syntax.formula_parser import parse_formula

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def _parse(text: str, horizon: float = 20.0) -> stl.StlFormula:
    f = parse_formula(text, lambda a, b: Span("t.yaml", 1, 1 + a, 1, 1 + b), horizon)
    return lower_formula(sc.mission(), f)


def test_paper_mockup_clauses() -> None:
    m = load_mission(str(FIXTURES / "paper_mockup.yaml"))
    spec = lower(m)
    names = [c.name for c in spec.clauses]
    n_d, n_t = len(m.drones), len(m.targets)
    assert len(names) == len(set(names))
    assert sum(n.startswith("ws[") for n in names) == n_d
    assert sum(n.startswith("dis[") for n in names) == n_d * (n_d - 1) // 2
    assert sum(n.startswith("tr[") for n in names) == n_t
    assert names[-1] == "req[ceiling]"
    text = format_spec(spec)
    assert "ws[d1]: always[0, 120] in(d1, workspace)\n" in text
    assert "req[ceiling]: always[0, 120] (z(d1) <= 13 and z(d2) <= 13)\n" in text
    assert text.count("\n") == len(names)
    req = spec.clause("req[ceiling]")
    assert req.span.file.endswith("paper_mockup.yaml") and req.span.line > 1
    tr = spec.clause(f"tr[{m.targets[0].name}]")
    assert tr.span == m.targets[0].span and tr.target == m.targets[0].name


def test_json_is_canonical_and_deterministic() -> None:
    m = load_mission(str(FIXTURES / "paper_mockup.yaml"))
    a, b = dump_spec_json(lower(m)), dump_spec_json(lower(m))
    assert a == b
    data = json.loads(a)
    assert data == spec_to_json(lower(m))
    assert data["clauses"][0]["formula"]["op"] == "always"
    assert json.dumps(data, sort_keys=True, indent=2) + "\n" == a


def test_requirement_lowering() -> None:
    f = _parse("payload(d1) >= 1 implies in(d1, rs1)")
    assert f == stl.Or(
        (
            stl.Not(stl.PayloadCmp("d1", CmpOp.GE, 1.0)),
            stl.InBox("d1", sc.mission().station("rs1").box, "rs1"),
        )
    )
    assert _parse("1 < payload(d2)") == stl.PayloadCmp("d2", CmpOp.GT, 1.0)
    g = _parse("always[0, T] in(d1, workspace)")
    assert isinstance(g, stl.Always) and g.interval == stl.Interval(0.0, 20.0)
    assert format_formula(_parse("x(d1) > 0 until[1, 2] speed(d1) <= 3")) == (
        "x(d1) > 0 until[1, 2] speed(d1) <= 3"
    )


def test_requirement_robustness_by_hand() -> None:
    sig = sc.signals()
    ev = Evaluator(sig)
    idx = np.array([0])
    # d1 peaks at z = 4.5 (over q1 and q2): ceiling 13 leaves 8.5 m
    assert ev.at(_parse("always[0, T] z(d1) <= 13"), idx)[0] == pytest.approx(8.5)
    # eventually within 5 s d1 is in q1: at t = 4 it is at q1's centre (0.5 m margin)
    assert ev.at(_parse("eventually[0, 5] in(d1, q1)"), idx)[0] == pytest.approx(0.5)
    assert ev.at(_parse("eventually[0, 3.5] in(d1, q1)"), idx)[0] == pytest.approx(-3.5)
    # d1 stays home until it is at q1 (home margin 0.5 before t = 4; q1 margin 0.5 at t = 4)
    assert ev.at(_parse("in(d1, rs1) until[0, 10] in(d1, q1)"), idx)[0] == pytest.approx(0.5)
    assert ev.at(_parse("payload(d1) >= 1"), idx)[0] == math.inf


def test_tr_without_any_install_is_minus_infinity() -> None:
    m, p = sc.mission(), sc.plan()
    idle = type(p)(
        p.mission,
        p.objective_kind,
        0.0,
        0.0,
        0.0,
        p.status,
        (DronePlan("d1", "rs1", "rs1", ()),),
        0.0,
        0.0,
    )
    sig = signals_from_plan(m, idle, sc.TIMES, sc.good_positions())
    res = evaluate_clause(lower(m).clause("tr[q1]"), Evaluator(sig))
    assert res.robustness == -math.inf
    with pytest.raises(ValueError, match="does not visit"):
        lower_scheduled(m, idle)


def test_spec_result_names_the_worst_clause() -> None:
    pos = sc.good_positions()
    pos["d1"][sc.at(1.0)] = (1.0, 8.5, 0.5)  # 0.5 m from d2, before d1's final landing
    res = evaluate(lower(sc.mission()), sc.signals(pos))
    assert res.worst == "dis[d1,d2]" and res.robustness == pytest.approx(-0.5)
    worst = res.clause("dis[d1,d2]")
    assert worst.worst_time == 1.0 and worst.drone == "d1" and not worst.satisfied
