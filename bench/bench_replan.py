"""Replanning benchmark: latency of `replan` and of `contingencies`.

- paper_mockup: d1 lost at the end of its first sortie (LAND_AT_STATION, the reserve d3
  takes over), d1 lost in flight on its second sortie (LAND_HERE), and station rs1 closing
  while d1 flies towards it; target < 2 s each.
- line_1span as shipped (three drones, no reserve): d1 lost between two installations of
  its last sortie, and station rs1 closing; target < 30 s.
- `missionc replan BUILD_DIR` end to end on a built folder (state read back, replan, files
  written) for the mid-sortie failure of each.
- the contingency table of each: full replans (one process, then two) and assignment only.
The base builds (assign + optimise) are not timed. Writes bench/results/replan.json, .md.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path
from typing import Any

from missionc import api
from missionc.assign import assign
from missionc.check.mission_file import load_mission_text
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan import ContingencyMode, contingencies, parse_event, replan
from missionc.trajectory import optimise
from missionc.verify import require_verified

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
FIXTURES = HERE.parent / "fixtures"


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


def command(name: str, text: str) -> dict[str, Any]:
    """`missionc replan BUILD_DIR --event TEXT` as the crew runs it (api.replan: read the
    build folder's state, replan, verify, write the artefacts), after an untimed build."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = api.build(FIXTURES / f"{name}.yaml", tmp).folder
        t0 = time.perf_counter()
        [(_, summary)] = api.replan(folder, [text])
        secs = time.perf_counter() - t0
    return {
        "case": f"{name} `missionc replan` end to end",
        "event": text,
        "seconds": round(secs, 3),
        "verified": "NOT verified" not in summary,
    }


def table(m: Mission, p: Plan, tr: Trajectory, mode: ContingencyMode, jobs: int) -> Any:
    t0 = time.perf_counter()
    tab, files = contingencies(m, p, tr, mode=mode, jobs=jobs)
    secs = time.perf_counter() - t0
    return tab, {"seconds": round(secs, 3), "jobs": jobs, "files": len(files), **tab.to_json()}


def main() -> None:
    rows: list[dict[str, Any]] = []
    tables: dict[str, Any] = {}
    text_tables: list[str] = []
    bases: dict[str, float] = {}
    commands: list[dict[str, Any]] = []
    for name in ("paper_mockup", "line_1span"):
        m, p, tr, bases[name] = build((FIXTURES / f"{name}.yaml").read_text(), f"{name}.yaml")
        d1 = p.drone_plan("d1").sorties
        if name == "paper_mockup":
            rows.append(case(m, p, tr, f"{name} end of sortie", f"d1 fails at {d1[0].land:g}"))
            t_fly = (d1[1].takeoff + d1[1].visits[0].start) / 2
            rows.append(case(m, p, tr, f"{name} in flight", f"d1 fails at {t_fly:g} land_here"))
            closing = (d1[1].takeoff + d1[1].visits[0].start) / 2
        else:
            last = d1[-1]
            mid = (last.visits[-3].end + last.visits[-2].start) / 2
            rows.append(case(m, p, tr, f"{name} between installs", f"d1 fails at {mid:g}"))
            closing = (last.takeoff + last.visits[0].start) / 2
        rows.append(case(m, p, tr, f"{name} station closes", f"station_closed rs1 {closing:g}"))
        commands.append(command(name, rows[-2]["event"]))
        for mode, jobs in (
            (ContingencyMode.REPLAN, 1),
            (ContingencyMode.REPLAN, 2),
            (ContingencyMode.ASSIGN, 1),
        ):
            tab, doc = table(m, p, tr, mode, jobs)
            tables[f"{name} {mode.value} jobs={jobs}"] = doc
            if jobs == 1:
                text_tables.append(tab.text())
    RESULTS.mkdir(exist_ok=True)
    doc = {
        "targets_s": {"paper_mockup": 2.0, "line_1span": 30.0},
        "base_build_s": {k: round(v, 2) for k, v in bases.items()},
        "replans": rows,
        "commands": commands,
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
    md += ["", "| command | event | s | verified |", "|---|---|---|---|"]
    for c in commands:
        md.append(f"| {c['case']} | `{c['event']}` | {c['seconds']:.2f} | {c['verified']} |")
    md += [
        "",
        "## Contingencies",
        "",
        "| mission, depth | s | rows | absorbed |",
        "|---|---|---|---|",
    ]
    for name, t in tables.items():
        n_ok = sum(1 for r in t["rows"] if r["absorbed"])
        md.append(f"| {name} | {t['seconds']:.2f} | {len(t['rows'])} | {n_ok} |")
    md += ["", "```", *"".join(text_tables).splitlines(), "```", ""]
    (RESULTS / "replan.md").write_text("\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
