"""Benchmark of the STL core: exact robustness of φ for 10 drones over 30 min at 20 Hz
(36,001 samples per drone) with 300 targets, plus the scheduled spec and smooth robustness.

Writes bench/results/stl.json and stl.md. The scenario is synthetic but complete: a mission,
a plan (6 sorties of 5 targets per drone) and piecewise-linear paths that follow the plan.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from missionc.ir.mission import (
    Box,
    Drone,
    Mission,
    ObjectiveKind,
    Obstacle,
    Origin,
    Safety,
    Station,
    Target,
    Timing,
)
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.stl.lower import lower, lower_scheduled
from missionc.stl.robustness import evaluate
from missionc.stl.signals import Signals, signals_from_plan
from missionc.stl.smooth_robustness import casadi_robustness, smooth_robustness

RESULTS = Path(__file__).resolve().parent / "results"

N_DRONES = 10
PER_DRONE = 30
CAPACITY = 5
HORIZON = 1800.0
TS = 0.05
FLY, HOLD, REFILL = 8.0, 5.0, 10.0


def _box(c: tuple[float, float, float], h: tuple[float, float, float]) -> Box:
    return Box((c[0] - h[0], c[1] - h[1], c[2] - h[2]), (c[0] + h[0], c[1] + h[1], c[2] + h[2]))


def scenario(
    n_drones: int = N_DRONES, per_drone: int = PER_DRONE, horizon: float = HORIZON
) -> tuple[Mission, Plan, Signals]:
    """Mission, plan and sampled paths of the benchmark."""
    n_t = n_drones * per_drone
    targets = tuple(
        Target(f"t{i:03d}", _box((10.0 * i, 0.0, 20.0), (0.5, 0.5, 0.5))) for i in range(n_t)
    )
    stations = tuple(
        Station(f"rs{j}", Box((300.0 * j + 140, -60.0, 0.0), (300.0 * j + 160, -40.0, 2.0)))
        for j in range(n_drones)
    )
    towers = tuple(
        Obstacle(f"tw{j}", _box((300.0 * j + 5.0, 0.0, 7.5), (1.0, 1.0, 7.5)))
        for j in range(n_drones + 1)
    )
    drones = tuple(
        Drone(
            f"d{j:02d}",
            f"rs{j}",
            f"rs{j}",
            CAPACITY,
            (5.0, 5.0, 3.0),
            (2.0, 2.0, 2.0),
            stations[j].box.center,
        )
        for j in range(n_drones)
    )
    mission = Mission(
        name="bench_stl",
        source_file="<bench>",
        source_sha256="",
        origin=Origin(0, 0, 0),
        workspace=Box((-50.0, -100.0, 0.0), (3100.0, 100.0, 60.0)),
        obstacles=towers,
        stations=stations,
        homes=(),
        targets=targets,
        drones=drones,
        timing=Timing(horizon, HOLD, REFILL, 1.0, TS),
        safety=Safety(3.0, 0.1),
    )
    times = np.round(np.arange(round(horizon / TS) + 1) * TS, 9)
    plans, positions = [], {}
    for j, d in enumerate(drones):
        pad = np.array(d.pad)
        knots_t, knots_p = [0.0], [pad]
        t = 10.0
        sorties = []
        mine = targets[j * per_drone : (j + 1) * per_drone]
        for s in range(per_drone // CAPACITY):
            takeoff = t
            knots_t.append(t)
            knots_p.append(pad)
            visits = []
            for q in mine[s * CAPACITY : (s + 1) * CAPACITY]:
                t += FLY
                c = np.array(q.box.center)
                knots_t += [t, t + HOLD]
                knots_p += [c, c]
                visits.append(Visit(q.name, t, t + HOLD))
                t += HOLD
            t += FLY
            land = t
            knots_t.append(t)
            knots_p.append(pad)
            last = s == per_drone // CAPACITY - 1
            refill_end = land if last else land + REFILL
            sorties.append(
                Sortie(d.name, s, d.start, d.start, takeoff, land, refill_end, tuple(visits), 0.0)
            )
            t = refill_end
        knots_t.append(horizon)
        knots_p.append(pad)
        kt, kp = np.array(knots_t), np.array(knots_p)
        positions[d.name] = np.stack([np.interp(times, kt, kp[:, a]) for a in range(3)], axis=1)
        plans.append(DronePlan(d.name, d.start, d.start, tuple(sorties)))
    plan = Plan(
        mission.name,
        ObjectiveKind.MAKESPAN,
        0.0,
        0.0,
        0.0,
        SolveStatus.OPTIMAL,
        tuple(plans),
        0.0,
        0.0,
    )
    return mission, plan, signals_from_plan(mission, plan, times, positions)


def _time(fn: object, repeat: int = 3) -> tuple[float, object]:
    """Best wall time of `repeat` calls and the last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()  # type: ignore[operator]
        best = min(best, time.perf_counter() - start)
    return best, out


def _cpu(fn: object, repeat: int = 3) -> float:
    """Best process CPU time of `repeat` calls (less sensitive to a loaded machine)."""
    best = float("inf")
    for _ in range(repeat):
        start = time.process_time()
        fn()  # type: ignore[operator]
        best = min(best, time.process_time() - start)
    return best


def casadi_figures() -> dict[str, float]:
    """Build the CasADi smooth robustness of a smaller scheduled spec (3 drones, 15 targets,
    6 min at 20 Hz) with symbolic positions; compare its value with the numpy backend."""
    import casadi as ca

    mission, plan, sig = scenario(3, 5, 360.0)
    spec = lower_scheduled(mission, plan)
    k = sig.n_samples
    ref = float(smooth_robustness(spec, sig))
    args = [sig.positions[d] for d in sig.positions]
    out: dict[str, float] = {"casadi_samples_per_drone": k, "casadi_clauses": len(spec.clauses)}
    for kind, sym in (("sx", ca.SX.sym), ("mx", ca.MX.sym)):
        start = time.perf_counter()
        pos = {d: sym(f"p_{d}", k, 3) for d in sig.positions}
        expr = casadi_robustness(spec, pos, sig.times)
        fn = ca.Function("rho", list(pos.values()), [expr])
        out[f"casadi_{kind}_build_s"] = round(time.perf_counter() - start, 4)
        out[f"casadi_{kind}_nodes"] = int(fn.n_nodes())
        start = time.perf_counter()
        value = float(fn(*args))
        out[f"casadi_{kind}_eval_s"] = round(time.perf_counter() - start, 4)
        out[f"casadi_{kind}_minus_numpy"] = float(f"{value - ref:.3e}")
    return out


def main() -> None:
    mission, plan, sig = scenario()
    t_lower, spec = _time(lambda: lower(mission))
    t_eval, res = _time(lambda: evaluate(spec, sig))  # type: ignore[arg-type]
    cpu_eval = _cpu(lambda: evaluate(spec, sig))  # type: ignore[arg-type]
    sched = lower_scheduled(mission, plan)
    t_sched, res_s = _time(lambda: evaluate(sched, sig))
    t_smooth, smooth = _time(lambda: smooth_robustness(sched, sig), repeat=1)
    figures = {
        "drones": N_DRONES,
        "targets": len(mission.targets),
        "samples_per_drone": sig.n_samples,
        "clauses": len(spec.clauses),  # type: ignore[attr-defined]
        "lower_s": round(t_lower, 4),
        "exact_phi_s": round(t_eval, 4),
        "exact_phi_cpu_s": round(cpu_eval, 4),
        "exact_phi_robustness": round(res.robustness, 6),  # type: ignore[attr-defined]
        "exact_scheduled_s": round(t_sched, 4),
        "exact_scheduled_robustness": round(res_s.robustness, 6),  # type: ignore[attr-defined]
        "smooth_scheduled_numpy_s": round(t_smooth, 4),
        "smooth_scheduled_robustness": round(float(smooth), 6),  # type: ignore[arg-type]
        "target_exact_phi_s": 1.0,
        **casadi_figures(),
    }
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "stl.json").write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")
    rows = "\n".join(f"| {k} | {v} |" for k, v in figures.items())
    (RESULTS / "stl.md").write_text(
        "# STL robustness benchmark\n\n| figure | value |\n|---|---|\n" + rows + "\n"
    )
    print(json.dumps(figures, indent=2, sort_keys=True))


if __name__ == "__main__":
    main()
