"""The scheduled specification as the trajectory NLPs read it (`trajectory/clauses.py`)."""

from __future__ import annotations

import dataclasses

import pytest
import stl_cases as sc

from missionc.ir.stl import ClauseKind, Eventually, OutBox
from missionc.stl.lower import lower, lower_scheduled
from missionc.trajectory.box_windows import all_windows
from missionc.trajectory.clauses import Hold, nlp_clauses


def test_every_clause_of_the_scheduled_spec_reaches_the_nlp() -> None:
    m, p = sc.mission(), sc.plan()
    c = nlp_clauses(lower_scheduled(m, p), m.timing)
    assert c.workspace == {"d1": m.workspace, "d2": m.workspace}
    assert c.obstacles["d1"] == (OutBox("d1", m.obstacles[0].box, "ob"),)
    rs1, q1, q2 = m.station("rs1").box, m.target("q1").box, m.target("q2").box
    assert c.holds["d1"] == (
        Hold(ClauseKind.TR, "q1", q1, 4, 6),
        Hold(ClauseKind.TR, "q2", q2, 12, 14),
        Hold(ClauseKind.RS, "rs1", rs1, 7, 9),
        Hold(ClauseKind.HM, "rs1", rs1, 16, 20),
    )
    assert c.holds["d2"] == (Hold(ClauseKind.HM, "rs2", m.station("rs2").box, 0, 20),)
    assert c.radius("d1", "d2") == c.radius("d2", "d1") == m.safety.separation
    assert c.requirements == ()


def test_the_windows_of_a_sortie_are_its_columns_then_its_holds() -> None:
    m, p = sc.mission(), sc.plan()
    w = all_windows(m, p, nlp_clauses(lower_scheduled(m, p), m.timing))
    soft = [(x.kind, x.name, x.ka, x.kb, x.sortie) for x in w["d1"].windows if not x.hard]
    assert soft == [
        ("target", "q1", 4, 6, 0),
        ("station", "rs1", 7, 9, 0),
        ("target", "q2", 12, 14, 1),
        ("home", "rs1", 16, 20, 1),
    ]
    second = [x.kind for x in w["d1"].windows if x.sortie == 1]
    assert second[0] == "column" and second[-2:] == ["target", "home"]  # columns first
    assert w["d2"].idle and w["d2"].windows == ()


def test_a_clause_the_nlp_cannot_carry_is_an_error_not_an_omission() -> None:
    m, p = sc.mission(), sc.plan()
    spec = lower_scheduled(m, p)
    tr = spec.clause("tr[q1]")
    changed = dataclasses.replace(tr, formula=Eventually(tr.formula.interval, tr.formula.child))  # type: ignore[union-attr]
    odd = dataclasses.replace(
        spec, clauses=tuple(changed if c.name == tr.name else c for c in spec.clauses)
    )
    with pytest.raises(ValueError, match=r"tr\[q1\]"):
        nlp_clauses(odd, m.timing)
    with pytest.raises(ValueError, match="scheduled"):
        nlp_clauses(lower(m), m.timing)
