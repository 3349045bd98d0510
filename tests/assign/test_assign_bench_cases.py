"""The assignment benchmark's missions (bench/assign_cases.py): every one passes the checker,
together they span the ranges the benchmark promises, the same index gives the same text, and
the geometry sweep's own missions are the ones it drew before the generator took wider
ranges. The summary of bench/bench_assign.py counts what it says it counts."""

from __future__ import annotations

import hashlib

from bench.assign_cases import N, case, cases, describe, generated, load
from bench.bench_assign import summary
from bench.sweep import mission_yaml

SWEEP_SEED_1 = "cfecff9c8aa68c88e3dbc4668ec23ed9474aa9b972beae47d6ac89402703f5ff"
"""sha256 of the texts of sweep missions 0–29 of seed 1 (`make bench`) as first drawn."""


def test_generated_missions_check_and_span_the_ranges() -> None:
    rows = [describe(load(generated(i))) for i in range(N)]
    assert N >= 30
    assert {r["spans"] for r in rows} == {1, 2, 3, 4, 5, 6}
    bends = [float(str(r["bend_deg"])) for r in rows]
    assert min(bends) == 0.0 and 45.0 < max(bends) <= 60.0
    assert {r["wires"] for r in rows} == {1, 2}
    assert {r["stations"] for r in rows} == {1, 2, 3, 4}
    drones = {int(str(r["drones"])) for r in rows}
    assert min(drones) == 2 and max(drones) == 8
    caps = [[int(c) for c in str(r["capacities"]).split(",")] for r in rows]
    assert {c for cs in caps for c in cs} == {2, 3, 4, 5, 6}
    assert any(len(set(cs)) > 1 for cs in caps) and any(len(set(cs)) == 1 for cs in caps)
    assert {r["reserves"] == 0 for r in rows} == {True, False}
    assert {r["ready_s"] == "" for r in rows} == {True, False}
    assert {r["objective"] for r in rows} == {"distance", "makespan"}
    targets = sorted(int(str(r["targets"])) for r in rows)
    assert targets[-1] <= 150 and sum(t <= 100 for t in targets) >= 0.8 * len(targets)
    horizons = [float(str(r["horizon_s"])) for r in rows]
    assert min(horizons) <= 300 and max(horizons) >= 3000


def test_cases_are_named_and_reproducible() -> None:
    names = [c.name for c in cases()]
    assert len(names) == len(set(names)) == N + 3
    assert {"paper_mockup", "line_1span", "line_10span"} <= set(names)
    assert all(case(n).text == c.text for n, c in zip(names, cases(), strict=True))


def test_the_sweep_draws_what_it_drew() -> None:
    text = "".join(mission_yaml(1, i).text for i in range(30))
    assert hashlib.sha256(text.encode()).hexdigest() == SWEEP_SEED_1


def test_summary_counts_worse_and_missing_plans() -> None:
    def row(name: str, targets: int, ours: float | None, peer: float | None) -> dict[str, object]:
        r: dict[str, object] = {"name": name, "targets": targets, "ours": ours, "ours_s": 2.0}
        r.update(pyvrp=peer, pyvrp_run=True)
        if ours is not None:
            r["gap"] = 0.02
        if ours is not None and peer is not None:
            r["ratio"] = ours / peer
        return r

    rows = [
        row("a", 10, 100.0, 100.0),
        row("b", 20, 110.0, 100.0),
        row("c", 30, None, 100.0),
        row("d", 200, 90.0, 100.0),
        row("e", 40, None, None),
    ]
    s = summary(rows)
    assert s["ours_worse"] == 1 and s["pyvrp_plan_ours_none"] == 1
    assert s["ratio_worst"] == 1.1 and s["ratio_median"] == 1.0
    assert s["ours_planned"] == 3 and s["pyvrp_planned"] == 4
    assert s["time_worst_small_s"] == 2.0
