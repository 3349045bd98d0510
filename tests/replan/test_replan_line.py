"""A failure between two installations on line_1span (with a reserve drone added at rs2).

Slow (the base build of the line takes over a minute on 2 cores): run with MISSIONC_SLOW=1; the
same case is timed by bench/bench_replan.py."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from missionc.assign import assign
from missionc.replan import parse_event, replan
from missionc.syntax.load import load_mission_text
from missionc.trajectory import optimise
from missionc.verify import require_verified

RESERVE = (
    "  - {name: d4, start: rs2, capacity: 5, max_velocity: [3, 3, 2], max_acceleration: 2,\n"
    "     pad: [229, -35, 1], role: reserve}\n"
)


@pytest.mark.slow
@pytest.mark.skipif(
    not os.environ.get("MISSIONC_SLOW"), reason="line_1span takes minutes (MISSIONC_SLOW=1)"
)
def test_line_failure_between_installs_replans_and_verifies() -> None:
    text = Path("fixtures/line_1span.yaml").read_text()
    i = text.index("\ntiming:")
    m = load_mission_text(text[: i + 1] + RESERVE + text[i + 1 :], "line_1span+d4.yaml")
    p = assign(m)
    tr = optimise(m, p)
    require_verified(m, p, tr)
    last = p.drone_plan("d1").sorties[-1]
    t = (last.visits[-3].end + last.visits[-2].start) / 2  # between two installations
    r = replan(m, p, tr, parse_event(f"d1 fails at {t:g}", m))
    assert r.verdict.satisfied and r.verdict.robustness >= m.safety.epsilon
    before = [v.target for _, _, v in r.plan.visits() if v.end <= t]
    after = [v.target for _, _, v in r.plan.visits() if v.end > t]
    assert not set(before) & set(after)
    assert sorted(before + after) == sorted(q.name for q in m.targets)
    cut = r.plan.drone_plan("d1").sorties[-1]
    assert cut.targets == tuple(v.target for v in last.visits if v.end <= t)
    assert {b for _, a, b in r.diff.reassigned} and all(a == "d1" for _, a, _ in r.diff.reassigned)
