"""Benchmark of emission on the ten-span fixture (45 min horizon, 6 drones, ~280 targets).

The mission comes from fixtures/line_10span.yaml through the loader; the plan and the
trajectories are made by hand (chunks of `capacity` consecutive targets, each flown by the
drone whose station is nearest: vertical climb, 2 m/s legs between target centres, T_ins hold,
return and landing; eased polylines sampled by the quintic primitives). Measures the time of
each part of `emit_artefacts`, artefact sizes, and the waypoint reduction (kept waypoints,
largest deviation) for several path tolerances. Writes bench/results/emit.json and emit.md.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import time
from pathlib import Path

import numpy as np

from missionc.check.mission_file import load_mission
from missionc.emit import emit_artefacts
from missionc.emit.autopilot import build_sorties, check_flown, flown_positions, sample_fleet
from missionc.ir.mission import Mission
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.ir.verdict import ClauseResult, Verdict

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
SPEED = 2.0

Vec = tuple[float, float, float]
Key = tuple[float, Vec]


def _sortie_keys(
    mission: Mission, drone: str, k: int, targets: list[str], t0: float
) -> tuple[Sortie, list[Key]]:
    d = mission.drone(drone)
    pad = d.pad
    centres = [mission.target(t).box.center for t in targets]
    z = max(c[2] for c in centres) + 0.0
    t = t0
    keys: list[Key] = [(t, pad)]
    t += math.ceil(max(4.0, (z - pad[2]) / 1.5))
    here: Vec = (pad[0], pad[1], z)
    keys.append((t, here))
    visits = []
    for name, c in zip(targets, centres, strict=True):
        t += math.ceil(max(3.0, math.dist(here, c) / SPEED))
        keys.append((t, c))
        start = t
        t += math.ceil(mission.timing.t_install)
        keys.append((t, c))
        visits.append(Visit(name, start, t))
        here = c
    above: Vec = (pad[0], pad[1], z)
    t += math.ceil(max(3.0, math.dist(here, above) / SPEED))
    keys.append((t, above))
    t += math.ceil(max(4.0, (z - pad[2]) / 1.5))
    keys.append((t, pad))
    length = sum(math.dist(a[1], b[1]) for a, b in itertools.pairwise(keys))
    refill = t + math.ceil(mission.timing.t_refill)
    return Sortie(drone, k, d.start, d.start, t0, t, refill, tuple(visits), length), keys


def _eased(name: str, keys: list[Key], n: int) -> DroneTrajectory:
    times = np.array([k[0] for k in keys])
    pts = np.array([k[1] for k in keys])
    t = np.arange(n + 1, dtype=np.float64)
    i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(keys) - 2)
    t0, t1 = times[i], times[i + 1]
    s = np.clip((t - t0) / np.maximum(t1 - t0, 1e-9), 0.0, 1.0)
    f = (1 - np.cos(np.pi * s)) / 2
    df = np.where(
        (s > 0) & (s < 1), np.pi / (2 * np.maximum(t1 - t0, 1e-9)) * np.sin(np.pi * s), 0.0
    )
    a, b = pts[i], pts[i + 1]
    pos = a + (b - a) * f[:, None]
    vel = (b - a) * df[:, None]
    return DroneTrajectory(name, tuple(map(tuple, pos)), tuple(map(tuple, vel)))  # type: ignore[arg-type]


def scenario(mission: Mission) -> tuple[Plan, Trajectory, Verdict]:
    """A hand plan: chunks of consecutive targets to a drone of the nearest station."""
    drones = sorted(mission.active_drones, key=lambda d: d.name)
    cap = min(d.capacity for d in drones)
    targets = sorted(mission.targets, key=lambda t: t.line_index or 0)
    chunks = [targets[i : i + cap] for i in range(0, len(targets), cap)]
    # One drone of a station flies at a time (drones sharing a station would otherwise meet).
    stations = sorted({d.start for d in drones})
    free = {st: 30.0 * j for j, st in enumerate(stations)}
    keys: dict[str, list[Key]] = {d.name: [(0.0, d.pad)] for d in drones}
    sorties: dict[str, list[Sortie]] = {d.name: [] for d in drones}
    n = int(mission.timing.horizon / mission.timing.period)
    for chunk in chunks:
        cx = float(np.mean([t.box.center[0] for t in chunk]))
        order = sorted(
            drones,
            key=lambda d: (abs(d.pad[0] - cx) // 200, free[d.start], len(sorties[d.name]), d.name),
        )
        d = order[0]
        s, ks = _sortie_keys(
            mission, d.name, len(sorties[d.name]), [t.name for t in chunk], free[d.start]
        )
        if s.refill_end > mission.timing.horizon:
            continue
        sorties[d.name].append(s)
        keys[d.name].extend(ks)
        free[d.start] = s.refill_end
    dps = tuple(
        DronePlan(d.name, d.start, d.start, tuple(sorties[d.name]))
        for d in drones
        if sorties[d.name]
    )
    plan = Plan(
        mission.name,
        mission.objective.kind,
        0.0,
        0.0,
        0.0,
        SolveStatus.OPTIMAL,
        dps,
        sum(p.length for p in dps),
        max(p.finish for p in dps),
    )
    trajs = []
    for d in mission.drones:
        ks = keys.get(d.name, [(0.0, d.pad)])
        ks = [*ks, (float(n), ks[-1][1])] if ks[-1][0] < n else ks
        if len(ks) == 1:
            ks = [ks[0], (float(n), ks[0][1])]
        trajs.append(_eased(d.name, ks, n))
    traj = Trajectory(mission.name, mission.timing.period, tuple(trajs), "epigraph")
    verdict = Verdict(
        True,
        0.1,
        mission.safety.epsilon,
        mission.timing.sample_period,
        (ClauseResult("ws", 0.1, 0.0, None),),
        (),
    )
    return plan, traj, verdict


def main() -> None:
    mission = load_mission(ROOT / "fixtures" / "line_10span.yaml")
    plan, traj, verdict = scenario(mission)
    n_sorties = sum(len(p.sorties) for p in plan.drones)
    n_visits = len(plan.visits())
    out: dict[str, object] = {
        "mission": mission.name,
        "drones": len(mission.drones),
        "horizon_s": mission.timing.horizon,
        "sorties": n_sorties,
        "visits": n_visits,
    }
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    fleet = sample_fleet(mission, traj)
    timings["sample"] = time.perf_counter() - t0
    reduction = []
    for tol in (0.1, 0.25, 1.0):
        m = dataclasses.replace(
            mission, export=dataclasses.replace(mission.export, path_tolerance=tol)
        )
        t0 = time.perf_counter()
        builds, diags = build_sorties(m, plan, fleet)
        dt = time.perf_counter() - t0
        t0 = time.perf_counter()
        unsafe = check_flown(m, fleet.times, flown_positions(fleet, builds))
        dt_check = time.perf_counter() - t0
        flight = sum(b.mission.flown.land - b.mission.flown.takeoff for b in builds.values())
        reduction.append(
            {
                "tolerance_m": tol,
                "waypoints": sum(b.mission.waypoint_count for b in builds.values()),
                "items": sum(len(b.mission.items) for b in builds.values()),
                "samples_in_flight": round(flight / mission.timing.sample_period),
                "max_deviation_m": max(b.max_deviation for b in builds.values()),
                "max_items_per_sortie": max(len(b.mission.items) for b in builds.values()),
                "diagnostics": sorted({d.code for d in diags + unsafe}),
                "reduce_s": round(dt, 3),
                "safety_check_s": round(dt_check, 3),
            }
        )
    out["reduction"] = reduction
    t0 = time.perf_counter()
    files = emit_artefacts(mission, plan, traj, verdict, tool_version="bench")
    timings["emit_artefacts_total"] = time.perf_counter() - t0
    out["timings_s"] = {k: round(v, 3) for k, v in timings.items()}
    out["bytes"] = {
        "trajectory.mcap": len(files["trajectory.mcap"]),
        "manifest.json": len(files["manifest.json"]),
        "all_csv": sum(len(v) for k, v in files.items() if k.endswith(".csv")),
        "all_mission_files": sum(
            len(v) for k, v in files.items() if k.endswith((".plan", ".waypoints"))
        ),
    }
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "emit.json").write_text(json.dumps(out, indent=2, sort_keys=True) + "\n")
    lines = [
        f"# Emission on {mission.name}: {len(mission.drones)} drones, {n_sorties} sorties, "
        f"{n_visits} targets, {mission.timing.horizon:g} s",
        "",
        "| tolerance (m) | waypoints | items | samples in flight | max deviation (m) "
        "| reduce (s) | safety check (s) | diagnostics |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in reduction:
        lines.append(
            f"| {r['tolerance_m']} | {r['waypoints']} | {r['items']} | {r['samples_in_flight']} | "
            f"{r['max_deviation_m']:.3f} | {r['reduce_s']} | {r['safety_check_s']} | "
            f"{', '.join(r['diagnostics']) or '-'} |"  # type: ignore[arg-type]
        )
    lines += [
        "",
        f"emit_artefacts total: {timings['emit_artefacts_total']:.1f} s; "
        f"trajectory.mcap {len(files['trajectory.mcap']) / 1e6:.1f} MB",
        "",
    ]
    (RESULTS / "emit.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
