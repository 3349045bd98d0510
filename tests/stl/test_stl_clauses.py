"""Each clause kind on a trajectory that satisfies it and one that violates it, with the
robustness computed by hand (tests/stl/stl_cases.py describes the scene)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import stl_cases as sc

from missionc.stl.lower import lower, lower_scheduled
from missionc.stl.robustness import Evaluator, evaluate, evaluate_clause
from missionc.stl.signals import payload_signal


def _value(spec_name: str, positions: dict[str, np.ndarray], scheduled: bool = False) -> float:
    m = sc.mission()
    spec = lower_scheduled(m, sc.plan()) if scheduled else lower(m)
    ev = Evaluator(sc.signals(positions))
    return evaluate_clause(spec.clause(spec_name), ev).robustness


def test_payload_signal_is_left_continuous() -> None:
    pay = payload_signal(sc.mission(), sc.plan(), "d1", sc.TIMES)
    assert pay[sc.at(6.0)] == 1 and pay[sc.at(6.5)] == 0  # drop just after the visit end
    assert pay[sc.at(9.0)] == 0 and pay[sc.at(9.5)] == 1  # refill just after refill_end
    assert pay[sc.at(14.0)] == 1 and pay[sc.at(14.5)] == 0
    assert (payload_signal(sc.mission(), sc.plan(), "d2", sc.TIMES) == 1).all()


def test_good_trajectory_satisfies_phi() -> None:
    for spec in (lower(sc.mission()), lower_scheduled(sc.mission(), sc.plan())):
        res = evaluate(spec, sc.signals())
        assert res.robustness == pytest.approx(0.5), res.worst
        assert all(c.robustness > 0 for c in res.clauses)


def test_ws() -> None:
    pos = sc.good_positions()
    assert _value("ws[d1]", pos) == pytest.approx(0.5)  # z = 0.5 above the floor
    pos["d1"][sc.at(2.5)] = (1.0, 1.0, -0.3)
    assert _value("ws[d1]", pos) == pytest.approx(-0.3)
    res = evaluate_clause(lower(sc.mission()).clause("ws[d1]"), Evaluator(sc.signals(pos)))
    assert res.worst_time == 2.5 and res.drone == "d1"


def test_obs() -> None:
    pos = sc.good_positions()
    pos["d1"][sc.at(8.0)] = (10.0, 5.0, 7.0)  # 1 m above the obstacle
    assert _value("obs[d1]", pos) == pytest.approx(min(1.0, 3.5))
    pos["d1"][sc.at(8.0)] = (10.0, 5.0, 5.0)  # inside: nearest faces are 1 m away
    assert _value("obs[d1]", pos) == pytest.approx(-1.0)


def test_dis() -> None:
    pos = sc.good_positions()
    # closest: d1 at q1's centre (4.5, 4.5, 4.5), d2 on its pad (1, 9, 0.5)
    assert _value("dis[d1,d2]", pos) == pytest.approx(math.sqrt(3.5**2 + 4.5**2 + 4**2) - 1.0)
    pos["d2"][sc.at(1.0)] = (1.0, 1.5, 0.5)
    assert _value("dis[d1,d2]", pos) == pytest.approx(0.5 - 1.0)


def test_tr_exact_and_scheduled() -> None:
    pos = sc.good_positions()
    assert _value("tr[q1]", pos) == pytest.approx(0.5)
    assert _value("tr[q1]", pos, scheduled=True) == pytest.approx(0.5)
    pos["d1"][sc.at(5.0)] = (5.3, 4.5, 4.5)  # 0.3 m out of the box during the install
    assert _value("tr[q1]", pos) == pytest.approx(-0.3)
    assert _value("tr[q1]", pos, scheduled=True) == pytest.approx(-0.3)


def test_tr_needs_the_install_event() -> None:
    # d2 hovers in q1 but installs nothing: that does not service q1; the best window is
    # d1's install at t = 6, made from its pad (3.5 m below q1)
    pos = sc.good_positions()
    pos["d1"][(sc.TIMES >= 4.0) & (sc.TIMES <= 6.0)] = sc.PAD1
    pos["d2"][(sc.TIMES >= 4.0) & (sc.TIMES <= 6.0)] = sc.Q1
    assert _value("tr[q1]", pos) == pytest.approx(-3.5)
    assert _value("tr[q1]", pos, scheduled=True) == pytest.approx(0.5 - 4.0)


def test_rs() -> None:
    pos = sc.good_positions()
    assert _value("rs[d1]", pos) == pytest.approx(0.5)
    assert _value("rs[d1]", pos, scheduled=True) == pytest.approx(0.5)
    pos["d1"][sc.at(8.0)] = (1.0, 3.0, 0.5)  # leaves the station during the refill
    assert _value("rs[d1]", pos) == pytest.approx(-1.0)
    assert _value("rs[d1]", pos, scheduled=True) == pytest.approx(-1.0)


def test_hm() -> None:
    pos = sc.good_positions()
    assert _value("hm[d1]", pos) == pytest.approx(0.5)
    assert _value("hm[d1]", pos, scheduled=True) == pytest.approx(0.5)
    pos["d1"][sc.at(18.0)] = (1.0, 1.0, 1.4)
    assert _value("hm[d1]", pos) == pytest.approx(-0.4)
    assert _value("hm[d1]", pos, scheduled=True) == pytest.approx(-0.4)
    # before the final landing the drone may leave home
    pos = sc.good_positions()
    pos["d1"][sc.at(10.0)] = (9.0, 9.0, 9.0)
    assert _value("hm[d1]", pos) == pytest.approx(0.5)


def test_scheduled_implies_exact_on_random_perturbations() -> None:
    rng = np.random.default_rng(3)
    m, p = sc.mission(), sc.plan()
    exact, sched = lower(m), lower_scheduled(m, p)
    for _ in range(20):
        pos = sc.good_positions()
        for d in pos:
            pos[d] = pos[d] + rng.normal(0, 0.25, pos[d].shape)
        sig = sc.signals(pos)
        r_s = evaluate(sched, sig).robustness
        r_e = evaluate(exact, sig).robustness
        if r_s > 0:
            assert r_e > 0
        assert r_e >= r_s - 1e-12
