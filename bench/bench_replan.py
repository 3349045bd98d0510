"""Replanning benchmark: latency of `replan` and of `contingencies`.

- paper_mockup: d1 lost at the end of its first sortie (LAND_AT_STATION, the reserve d3
  takes over), and d1 lost in flight on its second sortie (LAND_HERE); target < 2 s each.
- line_1span with a reserve drone `d4` waiting at rs2 (the fixture has none, and without
  one no failure late in the plan can be absorbed): d1 lost between two installations of
  its last sortie; target < 30 s.
- the contingency table of each (assignment only).
The base builds (assign + optimise) are not timed. Writes bench/results/replan.json, .md.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

from missionc.assign import assign
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan import contingencies, parse_event, replan
from missionc.syntax.load import load_mission_text
from missionc.trajectory import optimise
from missionc.verify import require_verified

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
FIXTURES = HERE.parent / "fixtures"
RESERVE_D4 = (
    "  - {name: d4, start: rs2, capacity: 5, max_velocity: [3, 3, 2], max_acceleration: 2,\n"
    "     pad: [229, -35, 1], role: reserve}\n"
)


def line_with_reserve() -> str:
    """line_1span.yaml with a reserve drone d4 at rs2 (added after the last drone)."""
    text = (FIXTURES / "line_1span.yaml").read_text()
    anchor = "\ntiming:"
    i = text.index(anchor)
    return text[: i + 1] + RESERVE_D4 + text[i + 1 :]


def build(text: str, name: str) -> tuple[Mission, Plan, Trajectory, float]:
    t0 = time.perf_counter()
    m = load_mission_text(text, name)
    p = assign(m)
    tr = optimise(m, p)
    require_verified(m, p, tr)
    return m, p, tr, time.perf_counter() - t0


def case(m: Mission, p: Plan, tr: Trajectory, label: str, text: str) -> dict[str, Any]:
    ev = parse_event(text, m)
    t0 = time.perf_counter()
    r = replan(m, p, tr, ev)
    secs = time.perf_counter() - t0
    return {
        "case": label,
        "event": text,
        "seconds": round(secs, 3),
        "phases_s": {k: round(v, 3) for k, v in sorted(r.seconds.items())},
        "robustness_m": round(r.verdict.robustness, 4),
        "satisfied": r.verdict.satisfied,
        "reassigned": [f"{q}: {a}->{b}" for q, a, b in r.diff.reassigned],
        "makespan_s": r.plan.makespan,
    }


def main() -> None:
    rows: list[dict[str, Any]] = []
    tables: dict[str, Any] = {}
    m, p, tr, base = build((FIXTURES / "paper_mockup.yaml").read_text(), "paper_mockup.yaml")
    end0 = p.drone_plan("d1").sorties[0].land
    s1 = p.drone_plan("d1").sorties[1]
    rows.append(case(m, p, tr, "paper_mockup end of sortie", f"d1 fails at {end0:g}"))
    t_fly = (s1.takeoff + s1.visits[0].start) / 2
    rows.append(case(m, p, tr, "paper_mockup in flight", f"d1 fails at {t_fly:g} land_here"))
    t0 = time.perf_counter()
    tab = contingencies(m, p, tr)
    tables["paper_mockup"] = {"seconds": round(time.perf_counter() - t0, 3), **tab.to_json()}
    text_tables = [tab.text()]
    m, p, tr, base_line = build(line_with_reserve(), "line_1span+d4.yaml")
    last = p.drone_plan("d1").sorties[-1]
    mid = (last.visits[-3].end + last.visits[-2].start) / 2
    rows.append(case(m, p, tr, "line_1span+d4 between installs", f"d1 fails at {mid:g}"))
    t0 = time.perf_counter()
    tab = contingencies(m, p, tr)
    tables["line_1span+d4"] = {"seconds": round(time.perf_counter() - t0, 3), **tab.to_json()}
    text_tables.append(tab.text())
    RESULTS.mkdir(exist_ok=True)
    doc = {
        "targets_s": {"paper_mockup": 2.0, "line_1span": 30.0},
        "base_build_s": {"paper_mockup": round(base, 2), "line_1span+d4": round(base_line, 2)},
        "replans": rows,
        "contingencies": tables,
    }
    (RESULTS / "replan.json").write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    md = ["# Replanning latency", "", "| case | event | s | robustness (m) | reassigned |"]
    md.append("|---|---|---|---|---|")
    for r in rows:
        md.append(
            f"| {r['case']} | `{r['event']}` | {r['seconds']:.2f} | {r['robustness_m']:.3f} | "
            f"{', '.join(r['reassigned'])} |"
        )
    md += ["", "## Contingencies (assignment only)", ""]
    for name, t in tables.items():
        md.append(f"{name}: {t['seconds']:.2f} s")
    md += ["", "```", *"".join(text_tables).splitlines(), "```", ""]
    (RESULTS / "replan.md").write_text("\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
