"""A failure between two installations on line_1span, as shipped (no reserve drone): the
other drones of the fleet take over the failed drone's remaining diverters."""

from __future__ import annotations

import dataclasses

from replan_cases import built

from missionc.replan import parse_event, replan


def test_line_failure_between_installs_replans_and_verifies() -> None:
    m, p, tr = built("fixtures/line_1span.yaml")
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
    assert cut.land < last.land  # it flies home from where it is, with nothing left to install
    moved = {q for q, _, _ in r.diff.reassigned}
    assert moved == {v.target for v in last.visits if v.end > t}
    assert all(a == "d1" and b != "d1" for _, a, b in r.diff.reassigned)
    # the other drones keep every sortie they flew before t (a refill may follow it now)
    for dp in p.drones:
        if dp.drone == "d1":
            continue
        flown = [dataclasses.replace(s, refill_end=s.land) for s in dp.sorties if s.land <= t]
        kept = r.plan.drone_plan(dp.drone).sorties[: len(flown)]
        assert [dataclasses.replace(s, refill_end=s.land) for s in kept] == flown
