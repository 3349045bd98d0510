"""The monolithic alternative against the hierarchy: the STL spec as one big-M MILP on HiGHS.

For each case (the mock-up fixture, then copies with fewer targets, drones and a shorter
horizon, `bench/reduced_mockup.py`) the same mission file is
- built by `missionc build --jobs 1 --no-cache` (our time: the assign and optimise stages
  from build_results.json; our robustness: the verdict's, from manifest.json), and
- encoded whole as one MILP (`bench/monolithic_milp.py`) and solved by HiGHS on one thread
  with a time limit; its trajectory and the visits and refills it chose go through the
  project's verifier (`missionc.verify.verifier.check`, φ = lower(mission)), which gives its
  exact robustness at T_s.
Cases run from the largest down; once a case solves to optimality the smaller ones are still
run, so the table shows where the MILP stops scaling. Writes bench/results/monolithic.json,
monolithic.md and the generated mission files in bench/results/monolithic/.
`python -m bench.bench_monolithic [TIME_LIMIT_S]` (default 600); `... md` rewrites
monolithic.md from monolithic.json.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from bench.monolithic_milp import PER_DEFAULT, MilpResult, solve, to_plan, to_trajectory
from bench.reduced_mockup import FIXTURE, reduced_mission
from missionc.check.mission_file import load_mission
from missionc.verify.verifier import check

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
MISSIONS = RESULTS / "monolithic"
MISSIONC = [sys.executable, "-m", "missionc.cli"]
PER = PER_DEFAULT

CASES: tuple[tuple[int, int, float] | None, ...] = (
    None,  # the fixture itself: 8 targets, 3 drones (one reserve), 120 s
    (4, 2, 80.0),
    (3, 1, 90.0),
    (2, 2, 60.0),
    (2, 1, 60.0),
    (1, 1, 45.0),
)
"""(targets, drones, horizon s) of the reduced copies; None: the fixture."""


def our_build(src: Path, out: Path) -> dict[str, Any]:
    """`missionc build SRC --jobs 1 --no-cache`: stage times and the verdict."""
    cmd = [*MISSIONC, "build", str(src), "-o", str(out), "--jobs", "1", "--no-cache"]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
    folder = out / src.stem
    if proc.returncode != 0 or not (folder / "manifest.json").exists():
        said = (proc.stdout + proc.stderr).splitlines()
        first = next((ln for ln in said if "error[" in ln), said[-1] if said else "no output")
        return {"failed": first.strip()}
    timings = json.loads((folder / "build_results.json").read_text())["timings_s"]
    verdict = json.loads((folder / "manifest.json").read_text())["verification"]
    return {
        "assign_s": timings["assign"],
        "optimise_s": timings["optimise"],
        "assign_optimise_s": round(timings["assign"] + timings["optimise"], 3),
        "robustness": verdict["robustness"],
        "satisfied": verdict["satisfied"],
    }


def milp_row(src: Path, time_limit: float) -> dict[str, Any]:
    """Solve the MILP of SRC; its size, status and the verifier's robustness of its answer."""
    mission = load_mission(src)
    r: MilpResult = solve(mission, per=PER, time_limit=time_limit)
    row: dict[str, Any] = {
        "binaries": r.size.binaries,
        "continuous": r.size.continuous,
        "constraints": r.size.rows,
        "nonzeros": r.size.nonzeros,
        "build_s": round(r.build_s, 2),
        "solve_s": round(r.solve_s, 2),
        "status": r.status,
        "has_solution": r.has_solution,
        "objective_rho": None if math.isnan(r.rho) else round(r.rho, 4),
        "bound_rho": round(r.bound, 4) if math.isfinite(r.bound) else None,
        "gap": round(r.gap, 4) if math.isfinite(r.gap) else None,
        "first_solution_s": round(r.improvements[0][0], 2) if r.improvements else None,
        "best_solution_s": round(r.improvements[-1][0], 2) if r.improvements else None,
        "improvements": [[round(t, 2), round(v, 4)] for t, v in r.improvements],
    }
    if r.has_solution:
        verdict = check(mission, to_plan(mission, r), to_trajectory(mission, r))
        row["verified_rho"] = round(verdict.robustness, 4)
        row["verified"] = verdict.satisfied
        row["findings"] = sorted({d.code for d in verdict.diagnostics})
        row["visits"] = [list(v) for v in r.visits]
        row["refills"] = [list(v) for v in r.refills]
    return row


def run_case(spec: tuple[int, int, float] | None, time_limit: float, work: Path) -> dict[str, Any]:
    if spec is None:
        src = FIXTURE
        name = "paper_mockup"
    else:
        name, text = reduced_mission(*spec)
        MISSIONS.mkdir(parents=True, exist_ok=True)
        src = MISSIONS / f"{name}.yaml"
        src.write_text(text)
    mission = load_mission(src)
    n = round(mission.timing.horizon / mission.timing.period)
    print(f"  {name}: our build", flush=True)
    ours = our_build(src, work / name)
    print(f"  {name}: {ours}", flush=True)
    print(f"  {name}: MILP (time limit {time_limit:g} s)", flush=True)
    milp = milp_row(src, time_limit)
    print(f"  {name}: {milp}", flush=True)
    return {
        "case": name,
        "file": src.relative_to(ROOT).as_posix(),
        "targets": len(mission.targets),
        "drones": len(mission.drones),
        "horizon_steps": n,
        "ours": ours,
        "milp": milp,
    }


def _cell(v: Any) -> str:
    return "–" if v is None else str(v)


def _ratio(a: float | None, b: float | None, digits: int = 1) -> str:
    if a is None or b is None or b == 0:
        return "–"
    return f"{a / b:.{digits}f}"


def _failed(text: str) -> str:
    """A failed build's diagnostic as one table cell (its first line, no pipes)."""
    first = text.splitlines()[0] if text else "?"
    return "failed: " + first.replace("|", "/")


def _summary(cases: list[dict[str, Any]]) -> list[str]:
    """Where the MILP stops scaling, read from the cases."""

    def names(pick: Any) -> str:
        got = [f"{c['case']} ({c['milp']['binaries']} binaries)" for c in cases if pick(c["milp"])]
        return ", ".join(got) or "none"

    return [
        "Where the MILP stops scaling (this run): solved to optimality within the limit: "
        + names(lambda m: m["status"] == "Optimal")
        + "; stopped at the limit with a solution: "
        + names(lambda m: m["status"] != "Optimal" and m["has_solution"])
        + "; no solution at all: "
        + names(lambda m: not m["has_solution"])
        + ".",
    ]


def markdown(data: dict[str, Any]) -> str:
    head = (
        "| case | targets | drones | steps | binaries | constraints | MILP s | first / best "
        "solution s | status | gap | "
        "MILP ρ (objective) | MILP ρ (verified) | our assign+optimise s | our ρ | time ratio "
        "MILP/ours | ρ ratio MILP/ours |"
    )
    lines = [
        "# The monolithic MILP against the hierarchy",
        "",
        f"`python -m bench.bench_monolithic` on {data['host']}; HiGHS {data['highs']}, one "
        f"thread, time limit {data['time_limit_s']:g} s per case.",
        "",
        head,
        "|" + "---|" * 16,
    ]
    for c in data["cases"]:
        m, o = c["milp"], c["ours"]
        ours_t = o.get("assign_optimise_s")
        ours_r = o.get("robustness")
        ver = m.get("verified_rho")
        ver_cell = (
            "–" if ver is None else f"{ver}" + ("" if m.get("verified") else " (not verified)")
        )
        lines.append(
            "| "
            + " | ".join(
                [
                    c["case"],
                    str(c["targets"]),
                    str(c["drones"]),
                    str(c["horizon_steps"]),
                    str(m["binaries"]),
                    str(m["constraints"]),
                    str(m["solve_s"]),
                    f"{_cell(m['first_solution_s'])} / {_cell(m['best_solution_s'])}",
                    m["status"],
                    _cell(m["gap"]),
                    _cell(m["objective_rho"]),
                    ver_cell,
                    _cell(ours_t) if "failed" not in o else _failed(o["failed"]),
                    _cell(ours_r),
                    ("" if m["status"] == "Optimal" else "≥ ") + _ratio(m["solve_s"], ours_t),
                    _ratio(ver, ours_r, 2),
                ]
            )
            + " |"
        )
    lines += ["", *_summary(data["cases"]), "", *(n + "\n" for n in NOTES)]
    return "\n".join(lines)


NOTES = [
    "What the MILP encodes (bench/monolithic_milp.py), on the waypoint grid of period T: the "
    "project's quintic primitives as linear rows in (p, v) with |v| ≤ v_max at the waypoints "
    "and the exact peak-acceleration bound on δ; ws at the waypoints and 3 samples inside each "
    "segment; obs as six face binaries per obstacle, drone and segment (the face holds at "
    "the segment's samples); dis as six binaries per pair and segment on the largest coordinate "
    "difference (a lower bound of the distance, so conservative); tr as one binary per target, "
    "drone and start waypoint, exactly one visit per target, the box held with margin ρ over "
    "T_ins; rs as a payload count per drone and waypoint (0 ≤ c ≤ capacity, −1 after each "
    "install, back up to capacity after a station held for T_rs); hm as a monotone done "
    "binary that holds the home box; the ceiling requirement; a drone holds at most one "
    "region at a time and holds it at rest. Objective: max ρ subject to ρ ≥ 0 (stlpy's "
    "robustness objective). Every drone of the file may fly, the reserve too.",
    "Left out of the MILP: the take-off and landing columns and the autopilot legs (vehicle "
    "rules, not clauses of φ), the energy term, separation as a Euclidean distance (L∞ "
    "instead), and ws/obs/dis between its samples. Events (replans) are not in the reduced "
    "files; the fixture's event only adds a replan stage, which is not timed.",
    "MILP ρ (objective): HiGHS's value of ρ. MILP ρ (verified): the project's verifier on "
    "the MILP's waypoints and the plan its binaries give (φ = lower(mission), exact at T_s, "
    "with the checks between samples and the limits). Our ρ: the verdict of `missionc build`. "
    "Time ratio: the MILP's solve time over our assign + optimise stages of the same file "
    "(≥ when the MILP stopped at its time limit). ρ ratio: the MILP's verified ρ over ours.",
]


def main(time_limit: float = 600.0) -> None:
    import highspy

    RESULTS.mkdir(exist_ok=True)
    host = f"{os.cpu_count()} cores, load at start {tuple(round(x, 2) for x in os.getloadavg())}"
    h = highspy.Highs()
    version = f"{h.versionMajor()}.{h.versionMinor()}.{h.versionPatch()}"
    data: dict[str, Any] = {"host": host, "highs": version, "time_limit_s": time_limit, "per": PER}
    cases = []
    with tempfile.TemporaryDirectory(prefix="missionc-bench-monolithic-") as tmp:
        for spec in CASES:
            cases.append(run_case(spec, time_limit, Path(tmp)))
    data["cases"] = cases
    (RESULTS / "monolithic.json").write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    (RESULTS / "monolithic.md").write_text(markdown(data))
    print(markdown(data))


def rewrite_markdown() -> None:
    """monolithic.md again from monolithic.json (no solve)."""
    data = json.loads((RESULTS / "monolithic.json").read_text())
    (RESULTS / "monolithic.md").write_text(markdown(data))


if __name__ == "__main__":
    if sys.argv[1:] == ["md"]:
        rewrite_markdown()
    else:
        main(float(sys.argv[1]) if len(sys.argv) > 1 else 600.0)
