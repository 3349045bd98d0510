"""Assignment benchmark: our stage against PyVRP alone, on the same legs and wall time.

Input: the cases of `bench.assign_cases` (`python -m bench.bench_assign [--only NAME ...]
[--first I] [--n N] [--timeout S]`; a subset replaces its rows in the last results and keeps
the others). Output: bench/results/assign.json and assign.md: per mission its parameters,
our objective (m for distance, s for makespan), proven bound, gap, status, method and wall
time of `missionc.assign.solve.solve(mission)` under the mission's own solver settings; the
objective of PyVRP alone on the same legs (`missionc.assign.incumbent.pyvrp_alone`) given
our wall time (at least 1 s), and the ratio ours / PyVRP; then a summary (worst and median
ratio, how often we are worse or have no plan where PyVRP has one, gaps and times).

Each mission runs in its own process (`--one NAME`, printing its row as JSON) under a time
limit (`--timeout`, default three times the mission's assignment time limit plus 60 s), so
that a hang or a crash costs one row, not the table.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from bench.assign_cases import Case, case, cases, describe, load
from missionc.ir.mission import Mission

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
PEER_MIN_SECONDS = 1.0
SMALL = 100
"""Targets at most, of the instances whose gap and time the summary quotes apart."""
WORSE = 1e-6
"""Relative excess over PyVRP's objective counted as worse (float noise below)."""
Row = dict[str, object]
Peer = Callable[[Mission, float], "float | None"]


def _peer() -> Peer | None:
    """PyVRP alone on the stage's legs, when the installed stage provides it."""
    try:
        module = importlib.import_module("missionc.assign.incumbent")
    except ImportError:
        return None
    fn = getattr(module, "pyvrp_alone", None)
    return fn if callable(fn) else None


def _num(x: float, digits: int = 3) -> float | None:
    return round(x, digits) if math.isfinite(x) else None


def run_one(c: Case, report: Callable[[Row], None] | None = None) -> Row:
    """Solve one case, then give PyVRP alone the same wall time; the row as JSON-able data
    (also given to `report` before PyVRP runs, so that a time-out there keeps our side)."""
    from missionc.assign.solve import solve
    from missionc.diagnostics import MissionError

    mission = load(c)
    row: Row = {"name": c.name, "source": c.source, **describe(mission)}
    row["load1"] = round(os.getloadavg()[0], 2)
    start = time.perf_counter()
    try:
        plan, out = solve(mission)
    except MissionError as exc:
        row["ours_s"] = round(time.perf_counter() - start, 2)
        row["ours"] = None
        row["codes"] = [d.code for d in exc.diagnostics]
        row["message"] = "; ".join(d.message for d in exc.diagnostics)[:400]
    else:
        row["ours_s"] = round(time.perf_counter() - start, 2)
        row["ours"] = _num(plan.objective)
        row["bound"] = _num(plan.bound)
        row["gap"] = round(plan.gap, 6)
        row["status"] = plan.status.value
        row["method"] = out.method
        row["columns"] = out.n_columns
        row["sorties"] = sum(len(p.sorties) for p in plan.drones)
        row["distance_m"] = round(plan.total_distance, 3)
        row["makespan_s"] = round(plan.makespan, 3)
    if report is not None:
        report(row)
    peer = _peer()
    budget = max(PEER_MIN_SECONDS, float(str(row["ours_s"])))
    row["pyvrp_budget_s"] = round(budget, 2)
    if peer is None:
        row["pyvrp"] = None
        row["pyvrp_run"] = False
        return row
    start = time.perf_counter()
    theirs = peer(mission, budget)
    row["pyvrp_s"] = round(time.perf_counter() - start, 2)
    row["pyvrp_run"] = True
    row["pyvrp"] = None if theirs is None else round(theirs, 3)
    ours = row["ours"]
    if theirs is not None and isinstance(ours, float):
        row["ratio"] = round(ours / theirs, 5) if theirs > 0 else None
    return row


def _timeout(c: Case, given: float | None) -> float:
    if given is not None:
        return given
    return 3 * load(c).solver.assign_time_limit + 60.0


def run_in_process(c: Case, timeout: float) -> Row:
    """`run_one` in a subprocess with `timeout` seconds; a crash or a timeout as a row."""
    cmd = [sys.executable, "-m", "bench.bench_assign", "--one", c.name]
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        lines = out.strip().splitlines()
        row: Row = json.loads(lines[-1]) if lines else {"name": c.name}
        row["failure"] = f"timeout after {timeout:g} s" + (" (in PyVRP)" if lines else "")
    else:
        lines = proc.stdout.strip().splitlines()
        if proc.returncode == 0 and lines:
            row = json.loads(lines[-1])
        else:
            row = {"name": c.name, "failure": "crash: " + proc.stderr.strip()[-600:]}
    row["wall_s"] = round(time.perf_counter() - start, 2)
    if "failure" in row:
        row.update({"source": c.source, **describe(load(c))})
    print(_line(row), flush=True)
    return row


def _line(r: Row) -> str:
    if "failure" in r and "ours_s" not in r:
        return f"{r['name']}: {r['failure']}"
    ours = r.get("ours") if r.get("ours") is not None else ",".join(map(str, r.get("codes", [])))
    return (
        f"{r['name']}: ours {ours} ({r.get('status', '–')}, gap {r.get('gap', '–')}, "
        f"{r['ours_s']} s), PyVRP {r.get('pyvrp')}, ratio {r.get('ratio', '–')}"
    )


def _commit() -> str:
    proc = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT
    )
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no", "missionc"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    return proc.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _f(r: Row, key: str) -> float | None:
    v = r.get(key)
    return float(v) if isinstance(v, int | float) else None


def _stat(values: list[float], pick: str) -> float | None:
    if not values:
        return None
    return max(values) if pick == "worst" else statistics.median(values)


def summary(rows: Sequence[Row]) -> Row:
    """The figures of the summary block (see the module docstring)."""
    ratios = [x for r in rows if (x := _f(r, "ratio")) is not None]
    planned = [r for r in rows if _f(r, "ours") is not None]
    small = [r for r in planned if int(str(r["targets"])) <= SMALL]
    gaps = [float(str(r["gap"])) for r in planned]
    small_gaps = [float(str(r["gap"])) for r in small]
    small_times = [
        float(str(r["ours_s"])) for r in rows if "ours_s" in r and int(str(r["targets"])) <= SMALL
    ]
    ten = next((r for r in rows if r["name"] == "line_10span"), None)
    return {
        "instances": len(rows),
        "ours_planned": len(planned),
        "pyvrp_run": sum(1 for r in rows if r.get("pyvrp_run")),
        "pyvrp_planned": sum(1 for r in rows if r.get("pyvrp") is not None),
        "failures": sum(1 for r in rows if "failure" in r),
        "ratio_worst": _stat(ratios, "worst"),
        "ratio_median": _stat(ratios, "median"),
        "ours_worse": sum(1 for x in ratios if x > 1 + WORSE),
        "pyvrp_plan_ours_none": sum(
            1 for r in rows if r.get("pyvrp") is not None and r.get("ours") is None
        ),
        "gap_median": _stat(gaps, "median"),
        "gap_worst": _stat(gaps, "worst"),
        "gap_median_small": _stat(small_gaps, "median"),
        "gap_worst_small": _stat(small_gaps, "worst"),
        "time_median_small_s": _stat(small_times, "median"),
        "time_worst_small_s": _stat(small_times, "worst"),
        "line_10span_gap": None if ten is None else ten.get("gap"),
        "line_10span_s": None if ten is None else ten.get("ours_s"),
    }


def _pct(x: object) -> str:
    return f"{100 * float(str(x)):.2f} %" if isinstance(x, int | float) else "–"


def _v(x: object, fmt: str = "") -> str:
    if x is None or x == "":
        return "–"
    return format(x, fmt) if isinstance(x, int | float) and fmt else str(x)


def render(rows: Sequence[Row], commits: Sequence[str]) -> str:
    """assign.md: the summary, then one line per instance."""
    s = summary(rows)
    unit = {"distance": "m", "makespan": "s"}
    lines = [
        "# Assignment: missionc against PyVRP alone",
        "",
        "`python -m bench.bench_assign` (see its docstring): "
        f"{sum(1 for r in rows if r.get('source') == 'generated')} generated missions "
        f"(`bench/assign_cases.py`) and {sum(1 for r in rows if r.get('source') != 'generated')}"
        " of the fixtures. Ours: `solve(mission)` with the mission's own solver settings; "
        "PyVRP alone (`missionc.assign.incumbent.pyvrp_alone`) on the same legs with our wall "
        f"time (at least {PEER_MIN_SECONDS:g} s). Objectives in m (distance) or s (makespan); "
        "gap = (ours − bound) / ours; times are wall seconds on a shared machine (`load` is "
        "its 1-minute load average when the instance started).",
        f"Code: {', '.join(commits)}.",
        "",
        "## Summary",
        "",
        f"- instances: {s['instances']}; we have a plan on {s['ours_planned']}, PyVRP on "
        f"{s['pyvrp_planned']} of the {s['pyvrp_run']} it ran on"
        + (f"; {s['failures']} crashed or timed out" if s["failures"] else ""),
        f"- ratio ours / PyVRP: worst {_v(s['ratio_worst'], '.4f')}, median "
        f"{_v(s['ratio_median'], '.4f')}; ours worse on {s['ours_worse']}",
        f"- PyVRP has a plan and we have none: {s['pyvrp_plan_ours_none']}",
        f"- proven gap: median {_pct(s['gap_median'])}, worst {_pct(s['gap_worst'])} (all "
        f"with a plan); ≤ {SMALL} targets: median {_pct(s['gap_median_small'])}, worst "
        f"{_pct(s['gap_worst_small'])}",
        f"- our time, ≤ {SMALL} targets: median {_v(s['time_median_small_s'], '.1f')} s, "
        f"worst {_v(s['time_worst_small_s'], '.1f')} s",
        f"- line_10span: gap {_pct(s['line_10span_gap'])}, time {_v(s['line_10span_s'], '.1f')} s",
        "",
        "## Instances",
        "",
        "| mission | spans | bend ° | wires | stations | drones | capacities | reserves "
        "| ready s | horizon s | objective | targets | ours | bound | gap | status | method "
        "| our s | PyVRP | PyVRP s | ours/PyVRP | load |",
        "|" + "---|" * 22,
    ]
    for r in rows:
        ours = (
            f"{r['ours']} {unit.get(str(r['objective']), '')}"
            if r.get("ours") is not None
            else (",".join(map(str, r.get("codes", []))) or r.get("failure") or "–")
        )
        peer = "not run" if not r.get("pyvrp_run") else _v(r.get("pyvrp"))
        if r.get("pyvrp_run") and r.get("pyvrp") is None:
            peer = "no plan"
        if "ours_s" in r and r.get("failure"):
            peer = str(r["failure"])
        lines.append(
            f"| {r['name']} | {r['spans']} | {r['bend_deg']} | {r['wires']} | {r['stations']} "
            f"| {r['drones']} | {r['capacities']} | {r['reserves']} | {_v(r['ready_s'])} "
            f"| {r['horizon_s']:g} | {r['objective']} | {r['targets']} | {ours} "
            f"| {_v(r.get('bound'))} | {_pct(r.get('gap'))} | {_v(r.get('status'))} "
            f"| {_v(r.get('method'))} | {_v(r.get('ours_s'))} | {peer} "
            f"| {_v(r.get('pyvrp_s'))} | {_v(r.get('ratio'), '.4f')} | {_v(r.get('load1'))} |"
        )
    notes = [r for r in rows if r.get("message") or r.get("failure")]
    if notes:
        lines += ["", "## Without a plan", ""]
        lines += [f"- {r['name']}: {r.get('failure') or r.get('message')}" for r in notes]
    return "\n".join(lines) + "\n"


def write_results(new: Sequence[Row]) -> list[Row]:
    """Merge `new` rows into the last results (by name, in case order) and write both files."""
    order = {c.name: k for k, c in enumerate(cases())}
    path = RESULTS / "assign.json"
    old: list[Row] = []
    if path.exists():
        data = json.loads(path.read_text(encoding="utf-8"))
        old = data.get("instances", []) if isinstance(data, dict) else []
    fresh = {str(r["name"]) for r in new}
    rows = [r for r in old if r.get("name") in order and r["name"] not in fresh]
    rows = sorted([*rows, *new], key=lambda r: order[str(r["name"])])
    commits = sorted({str(r.get("commit", "?")) for r in rows})
    RESULTS.mkdir(exist_ok=True)
    data = {"summary": summary(rows), "commits": commits, "instances": rows}
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    (RESULTS / "assign.md").write_text(render(rows, commits), encoding="utf-8")
    return rows


def main(argv: list[str] | None = None) -> None:
    """`make bench` entry (every case) and the command line."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("--only", nargs="+", default=None, metavar="NAME", help="these cases")
    p.add_argument("--first", type=int, default=0, help="index of the first case")
    p.add_argument("--n", type=int, default=None, help="this many cases")
    p.add_argument("--timeout", type=float, default=None, help="seconds per case")
    p.add_argument("--one", metavar="NAME", help=argparse.SUPPRESS)
    args = p.parse_args([] if argv is None and __name__ != "__main__" else argv)
    if args.one:
        print(json.dumps(run_one(case(args.one), lambda r: print(json.dumps(r), flush=True))))
        return
    chosen = [case(n) for n in args.only] if args.only else cases()
    if not args.only:
        chosen = chosen[args.first :][: args.n]
    commit = _commit()
    rows = []
    for c in chosen:
        row = run_in_process(c, _timeout(c, args.timeout))
        row["commit"] = commit
        rows.append(row)
    write_results(rows)


if __name__ == "__main__":
    main()
