"""Trajectory benchmark: NLP time, iterations, robustness and energy.

- paper_mockup and line_1span (fixtures, plans from the assignment stage): both formulations
  (epigraph, smooth), energy weight 0 and the fixture's weight, and the epigraph solved as one
  joint NLP instead of per drone; targets: mock-up < 5 s, line_1span < 60 s.
- growth: generated straight lines of 1, 2 and 4 spans (epigraph, decomposed per drone).
The robustness reported is the verifier's (exact, at T_s, with the checks between samples).
Writes bench/results/trajectory.json and trajectory.md. `MISSIONC_BENCH_SMOOTH_MAX_S` (default
300) is IPOPT's CPU-time limit of a smooth run, and smooth runs are skipped for missions whose
epigraph run took longer than 1/10 of it. `MISSIONC_BENCH_TRAJECTORY_PARTS=growth` reruns the
growth lines only, keeping the fixture figures of the previous run.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from bench.straight_line import straight_line_yaml
from missionc.assign import assign
from missionc.check.mission_file import load_mission, load_mission_text
from missionc.diagnostics import MissionError
from missionc.ir.mission import Formulation, Mission
from missionc.ir.plan import Plan
from missionc.trajectory import TrajectorySettings, optimise_logged
from missionc.vehicle.primitives import energy
from missionc.verify import verify

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
FIXTURES = HERE.parent / "fixtures"
GROWTH_SPANS = (1, 2, 4)


def growth_yaml(spans: int) -> str:
    """A straight line of `spans` spans (bench/straight_line.py), one station beside every
    span with two drones; horizon 15 min (N = 900)."""
    return straight_line_yaml(
        f"line_{spans}span_traj",
        spans,
        [150 + 300 * k for k in range(spans)],
        drones_per_station=2,
        horizon="15 min",
        objective="{kind: makespan, energy_weight: 0.01}",
    )


def _variant(mission: Mission, formulation: Formulation, weight: float) -> Mission:
    return dataclasses.replace(
        mission,
        solver=dataclasses.replace(mission.solver, formulation=formulation),
        objective=dataclasses.replace(mission.objective, energy_weight=weight),
    )


def run_case(
    mission: Mission, plan: Plan, settings: TrajectorySettings | None = None
) -> dict[str, Any]:
    """Optimise and verify once; the figures of that run."""
    start = time.perf_counter()
    try:
        traj, log = optimise_logged(mission, plan, settings)
    except MissionError as exc:
        return {
            "optimise_s": round(time.perf_counter() - start, 3),
            "failed": [f"{d.code}: {d.message}" for d in exc.diagnostics],
        }
    seconds = time.perf_counter() - start
    t_v = time.perf_counter()
    verdict = verify(mission, plan, traj)
    verify_s = time.perf_counter() - t_v
    e = sum(
        energy(np.asarray(d.positions), np.asarray(d.velocities), traj.period) for d in traj.drones
    )
    return {
        "optimise_s": round(seconds, 3),
        "nlps": len(log.solutions),
        "iterations": sum(s.report.iterations for s in log.solutions),
        "largest_nlp_s": round(max(s.seconds for s in log.solutions), 3),
        "nlp_rho": round(min(s.rho for s in log.solutions), 4),
        "robustness": round(verdict.robustness, 4),
        "verified": verdict.satisfied,
        "energy": round(e, 3),
        "verify_s": round(verify_s, 3),
    }


def bench_mission(mission: Mission, smooth_max_s: float) -> dict[str, Any]:
    t0 = time.perf_counter()
    plan = assign(mission)
    out: dict[str, Any] = {
        "assign_s": round(time.perf_counter() - t0, 3),
        "drones": len(mission.drones),
        "targets": len(mission.targets),
        "periods": round(mission.timing.horizon / mission.timing.period),
        "fixture_energy_weight": mission.objective.energy_weight,
    }
    weights = sorted({0.0, mission.objective.energy_weight or 0.01})
    for form in (Formulation.EPIGRAPH, Formulation.SMOOTH):
        for w in weights:
            key = f"{form.value}_w{w:g}"
            epi = out.get(f"epigraph_w{w:g}", {})
            if form is Formulation.SMOOTH and epi.get("optimise_s", 0.0) > smooth_max_s / 10:
                out[key] = {"skipped": f"epigraph took > {smooth_max_s / 10:g} s"}
                continue
            cap = (
                TrajectorySettings(max_seconds=smooth_max_s) if form is Formulation.SMOOTH else None
            )
            out[key] = run_case(_variant(mission, form, w), plan, cap)
            print(key, out[key], flush=True)
    # one NLP over all drones instead of per drone + conflict re-solves
    w = mission.objective.energy_weight
    key = f"epigraph_joint_w{w:g}"
    out[key] = run_case(mission, plan, TrajectorySettings(decompose=False))
    print(key, out[key], flush=True)
    return out


def _md(results: dict[str, Any]) -> str:
    lines = ["# Trajectory benchmark", ""]
    lines.append(
        "| mission | case | optimise s | NLPs | iterations | largest NLP s | robustness | "
        "verified | energy |"
    )
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for name, res in results.items():
        for key, r in sorted(res.items()):
            if not isinstance(r, dict):
                continue
            if "skipped" in r or "failed" in r:
                why = r.get("skipped") or "; ".join(r["failed"])[:120]
                lines.append(
                    f"| {name} | {key} | {r.get('optimise_s', '')} | – | – | – | – | {why} | – |"
                )
                continue
            lines.append(
                f"| {name} | {key} | {r['optimise_s']} | {r['nlps']} | {r['iterations']} | "
                f"{r['largest_nlp_s']} | {r['robustness']} | {r['verified']} | {r['energy']} |"
            )
    lines += [
        "",
        "Sizes: "
        + ", ".join(
            f"{n}: {r['drones']} drones, {r['targets']} targets, N = {r['periods']}, "
            f"assign {r['assign_s']} s"
            for n, r in results.items()
            if "drones" in r
        ),
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    smooth_max_s = float(os.environ.get("MISSIONC_BENCH_SMOOTH_MAX_S", "300"))
    parts = os.environ.get("MISSIONC_BENCH_TRAJECTORY_PARTS", "fixtures,growth").split(",")
    results: dict[str, Any] = {}
    previous = RESULTS / "trajectory.json"
    if "fixtures" not in parts and previous.is_file():  # keep the fixture figures of a run
        old = json.loads(previous.read_text())
        results.update({k: v for k, v in old.items() if not k.startswith("growth_")})
    for name in ("paper_mockup", "line_1span") if "fixtures" in parts else ():
        print("==", name, flush=True)
        results[name] = bench_mission(load_mission(str(FIXTURES / f"{name}.yaml")), smooth_max_s)
    for spans in GROWTH_SPANS if "growth" in parts else ():
        print("== growth", spans, flush=True)
        m = load_mission_text(growth_yaml(spans), f"<growth {spans}>")
        t0 = time.perf_counter()
        try:
            plan = assign(m)
        except MissionError as exc:
            results[f"growth_{spans}span"] = {"assign_failed": str(exc)}
            continue
        res: dict[str, Any] = {
            "assign_s": round(time.perf_counter() - t0, 3),
            "drones": len(m.drones),
            "targets": len(m.targets),
            "periods": round(m.timing.horizon / m.timing.period),
        }
        res["epigraph_w0.01"] = run_case(m, plan)
        print(res, flush=True)
        results[f"growth_{spans}span"] = res
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "trajectory.json").write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
    (RESULTS / "trajectory.md").write_text(_md(results))


if __name__ == "__main__":
    main()
