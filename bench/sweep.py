"""Geometry sweep: whole builds of random but realistic power-line missions.

Input: a count and a seed (`python -m bench.sweep --n N --seed S [--first I] [--timeout S]
[--jobs J] [--keep DIR]`; `--first` starts at mission I, to split one sweep across runs).
Output: bench/results/sweep.json and sweep.md: per mission its parameters, outcome class,
stage, diagnostic codes, build time and the free space at its hold boxes under the old and
the new wire model (`bench.geometry_margins`), and the counts per class.

Each mission (`mission_yaml`) has 1–3 spans of 150–450 m along a line that bends by up to
60° at each tower (any heading), towers 25–60 m high standing on ground whose altitude
varies by up to ±15 m (each tower's `u`), one or two shield wires with sag and the phase
conductors below them (the default single-circuit tower, or a flat three-phase arm under two
shield wires), diverter spacing 8–25 m, 2–4 stations on both sides of the line, each on its
own ground (the line's ground where it stands), 2–8 drones (some reserve) of capacity 2–6,
horizons from tight to generous, objective distance or makespan, firmware ArduPilot or PX4,
altitudes relative or AMSL, and sometimes an event. The same (seed, index) always gives the
same text. Other ranges (`Ranges`: more spans and targets, one station, a capacity per
drone, drones available late) serve the assignment benchmark (`bench.assign_cases`); the
default ranges are the sweep's and give the same texts as before. Each build runs in its own
process (`--one FILE OUT`) under a time limit — verified by the exact verifier, its
autopilot paths re-checked (MC501) — and its outcome is one of
- `verified`: the build wrote its folder with a satisfied verdict;
- `diag:<code>`: a clean diagnostic (a MissionError), e.g. MC301 when the horizon is short;
  its stage is `check` (MC2xx), `assign` (MC3xx: no plan), `trajectory` (MC4xx) or `emit`;
- `traceback`: any other exception (always a bug);
- `timeout`: the build did not finish in time.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import subprocess
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"
MAX_TARGETS = 40
"""Diverters per mission at most (spacing is widened, then spans dropped, to stay below)."""
STAGES = {"1": "check", "2": "check", "3": "assign", "4": "trajectory", "5": "emit", "6": "replan"}
"""The stage of a diagnostic code's hundreds."""


@dataclass(frozen=True)
class Ranges:
    """What `mission_yaml` draws from; the defaults are the geometry sweep's."""

    spans: tuple[int, ...] = (1, 2, 2, 3, 3)
    """Span counts to choose from (before spans are dropped to stay within `max_targets`)."""
    stations: tuple[int, ...] = (2, 2, 3, 4)
    wires: tuple[int, ...] = (1, 1, 2)
    """Shield wire counts to choose from."""
    max_targets: int = MAX_TARGETS
    max_horizon: float = 1200.0
    """Largest horizon (s); the smallest is 150 s."""
    mixed_capacity: bool = False
    """Each drone its own capacity in 2–6 (otherwise one for the fleet)."""
    ready: bool = False
    """About half the drones available late (`available_from`), up to half the estimated
    work per drone, the horizon lengthened by their mean wait."""
    events: bool = True
    time_limit: float = 30.0
    """The mission's `solver.assignment.time_limit` (s)."""
    prefix: str = "sweep"
    """Mission names are `{prefix}_{seed}_{index:03d}`."""


SWEEP = Ranges()


@dataclass(frozen=True)
class Generated:
    name: str
    text: str
    params: dict[str, object]


def _fmt(x: float) -> str:
    return f"{x:.2f}".rstrip("0").rstrip(".")


def _diverters(length: float, footprint: float, keep: float, spacing: float) -> int:
    free = length - footprint - 2 * keep
    return 0 if free < 0 else math.floor(free / spacing) + 1


def _ground(pts: list[tuple[float, float]], bases: list[float], x: float, y: float) -> float:
    """The line's ground under the point nearest (x, y): linear between tower bases."""
    best = (math.inf, bases[0])
    for k in range(len(pts) - 1):
        (x0, y0), (x1, y1) = pts[k], pts[k + 1]
        dx, dy = x1 - x0, y1 - y0
        s = max(0.0, min(1.0, ((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)))
        d = math.hypot(x - x0 - s * dx, y - y0 - s * dy)
        if d < best[0]:
            best = (d, bases[k] + s * (bases[k + 1] - bases[k]))
    return best[1]


def _wires(
    rng: random.Random, counts: tuple[int, ...]
) -> tuple[list[tuple[str, float]], list[str]]:
    """Shield wires (name, lateral), as many as one of `counts` (1 or 2), and the conductor
    lines of the section (none: the default single-circuit tower)."""
    if rng.choice(counts) == 1:
        return [("sw", 0.0)], []
    lateral = round(rng.uniform(2.5, 5.0), 1)
    wires = [("swl", lateral), ("swr", -lateral)]
    if rng.random() < 0.5:
        return wires, []
    below = round(rng.uniform(6.0, 9.0), 1)
    spread = round(lateral + rng.uniform(0.5, 2.0), 1)
    return wires, [
        f"    - {{name: L{k + 1}, lateral: {lat:g}, below: {below:g}}}"
        for k, lat in enumerate((spread, 0.0, -spread))
    ]


def mission_yaml(seed: int, index: int, ranges: Ranges = SWEEP) -> Generated:
    """The mission text of member `index` of `seed` drawn from `ranges` (see the module
    docstring). Draws outside the sweep's ranges come from a second generator, so that the
    sweep's own draws stay in their order."""
    rng = random.Random(seed * 100_003 + index)
    extra = random.Random(f"{ranges.prefix}-{seed}-{index}")
    name = f"{ranges.prefix}_{seed}_{index:03d}"
    n_spans = rng.choice(ranges.spans)
    lengths = [rng.uniform(150, 450) for _ in range(n_spans)]
    heading = rng.choice((0.0, rng.uniform(-math.pi, math.pi)))
    max_bend = rng.choice((0.0, 15.0, 30.0, 45.0, 60.0)) if n_spans > 1 else 0.0
    turns = [0.0] + [math.radians(rng.uniform(-max_bend, max_bend)) for _ in lengths[1:]]
    height = rng.uniform(25, 60)
    foot = rng.choice((3.0, 4.0, 5.0))
    wires, conductor_lines = _wires(rng, ranges.wires)
    n_wires = len(wires)
    keep = rng.uniform(5, 15)
    spacing = rng.uniform(8, 25)
    while True:
        count = n_wires * sum(_diverters(L, foot, keep, spacing) for L in lengths)
        if count <= ranges.max_targets:
            break
        if spacing < 25:
            spacing = min(25.0, spacing * 1.15)
        elif len(lengths) > 1:
            lengths.pop()
            turns.pop()
        else:
            lengths[0] *= 0.85
    spacing = round(spacing, 1)
    count = n_wires * sum(_diverters(L, foot, keep, spacing) for L in lengths)
    # Tower positions along the (possibly bent) line, on ground within ±15 m.
    pts = [(0.0, 0.0)]
    dirs = []
    ang = heading
    for L, turn in zip(lengths, turns, strict=True):
        ang += turn
        dirs.append((math.cos(ang), math.sin(ang)))
        x, y = pts[-1]
        pts.append((x + L * math.cos(ang), y + L * math.sin(ang)))
    spread = rng.choice((0.0, 5.0, 10.0, 15.0))
    bases = [round(rng.uniform(-spread, spread), 1) for _ in pts]
    heights = [round(min(60.0, max(25.0, height + rng.uniform(-6, 6))), 1) for _ in pts]
    towers = [
        f"    - {{name: tw{k + 1}, position: [{_fmt(x)}, {_fmt(y)}, {b:g}], height: {h}, "
        f"footprint: [{foot:g}, {foot:g}]}}"
        for k, ((x, y), b, h) in enumerate(zip(pts, bases, heights, strict=True))
    ]
    sag = [round(rng.uniform(1.0, 0.012 * min(lengths) + 1.0), 1) for _ in wires]
    wire_lines = [
        f"    - {{name: {nm}, lateral: {lat:g}, height: 0, sag: {s:g}}}"
        for (nm, lat), s in zip(wires, sag, strict=True)
    ]
    conductors = ("  conductors:\n" + "\n".join(conductor_lines) + "\n") if conductor_lines else ""
    # Stations on both sides of the line, at random places along it, on their own ground.
    n_st = rng.choice(ranges.stations)
    total = sum(lengths)
    stations: list[tuple[str, tuple[float, float], float, float]] = []
    for k in range(n_st):
        along = total * (k + rng.uniform(0.25, 0.75)) / n_st
        span = 0
        while span + 1 < len(lengths) and along > sum(lengths[: span + 1]):
            span += 1
        s_along = along - sum(lengths[:span])
        dx, dy = dirs[span]
        off = (1 if k % 2 else -1) * rng.uniform(25, 80)
        x0, y0 = pts[span]
        cx, cy = x0 + s_along * dx - off * dy, y0 + s_along * dy + off * dx
        half = rng.choice((5.0, 6.0, 8.0))
        ground = round(_ground(pts, bases, cx, cy), 1)
        stations.append((f"rs{k + 1}", (cx, cy), half, ground))
    separation = rng.choice((3.0, 4.0, 5.0))
    n_dr = rng.choice((2, 3, 4, 5, 6, 8))
    n_res = rng.choice((0, 0, 1)) if n_dr > 2 else 0
    vh = round(rng.uniform(2.0, 6.0), 1)
    vz = round(rng.uniform(1.0, min(3.0, vh)), 1)
    acc = round(rng.uniform(1.0, 3.0), 1)
    cap = rng.randint(2, 6)
    caps = [extra.randint(2, 6) for _ in range(n_dr)] if ranges.mixed_capacity else [cap] * n_dr
    install = rng.choice((3, 5, 8))
    refill = rng.choice((5, 10, 20))
    # Horizon: a crude estimate of the work per active drone, scaled from tight to generous.
    active = n_dr - n_res
    mean_off = sum(
        min(math.dist(c, p) for p in pts) + total / (4 * n_st) for _, c, _, _ in stations
    ) / len(stations)
    sorties = math.ceil(count / (cap if not ranges.mixed_capacity else sum(caps) / n_dr))
    work = (
        sorties * (2 * mean_off / vh + 2 * height / vz + refill)
        + count * (install + spacing / vh + 2)
    ) / active
    factor = rng.choice((1.0, 1.3, 1.7, 2.5))
    ready = [0] * n_dr
    if ranges.ready:
        ready = [
            int(extra.uniform(0.05, 0.5) * work // 5 * 5) if extra.random() < 0.5 else 0
            for _ in range(n_dr)
        ]
    wait = sum(ready[:active]) / active
    horizon = int(max(150.0, min(ranges.max_horizon, factor * work + wait)) // 10 * 10)
    ready = [min(r, horizon // 2) for r in ready]
    drone_lines, station_lines = _fleet(stations, separation, caps, ready, n_res, (vh, vz, acc))
    objective = rng.choice(("distance", "distance", "makespan"))
    firmware = rng.choice(("ardupilot", "px4"))
    altitude = rng.choice(("relative", "amsl"))
    xs = [p[0] for p in pts] + [c[0] for _, c, _, _ in stations]
    ys = [p[1] for p in pts] + [c[1] for _, c, _, _ in stations]
    lo = (min(xs) - 25, min(ys) - 25)
    hi = (max(xs) + 25, max(ys) + 25)
    floor = min([*bases, *(g for *_, g in stations)])
    top = max(b + h for b, h in zip(bases, heights, strict=True)) + 20
    events = []
    if rng.random() < 0.3:
        t_ev = int(horizon * rng.uniform(0.15, 0.5))
        kind = rng.choice(("drone_failure", "drone_delay", "install_failure", "station_closed"))
        if kind == "drone_failure":
            mode = rng.choice(("land_at_station", "land_here"))
            events.append(f"  - {{name: ev1, kind: {kind}, drone: d1, time: {t_ev}, mode: {mode}}}")
        elif kind == "drone_delay":
            events.append(f"  - {{name: ev1, kind: {kind}, drone: d1, time: {t_ev}, delay: 30}}")
        elif kind == "install_failure":
            events.append(
                f"  - {{name: ev1, kind: {kind}, target: s01_{wires[0][0]}_01, time: {t_ev}}}"
            )
        else:
            events.append(f"  - {{name: ev1, kind: {kind}, station: rs{n_st}, time: {t_ev}}}")
    ws_lo = f"{_fmt(lo[0])}, {_fmt(lo[1])}, {floor:g}"
    ws_hi = f"{_fmt(hi[0])}, {_fmt(hi[1])}, {top:g}"
    text = f"""# Generated by bench/sweep.py (seed {seed}, mission {index}).
mission: {name}
origin: {{lat: {rng.uniform(36, 55):.4f}, lon: {rng.uniform(-8, 15):.4f}, alt: 100.0}}
workspace: {{min: [{ws_lo}], max: [{ws_hi}]}}
powerline:
  towers:
{chr(10).join(towers)}
  wires:
{chr(10).join(wire_lines)}
{conductors}  spacing: {spacing:g} m
  keep_clear: {keep:.1f} m
  hold: {{size: [1.0, 1.0, 0.8], above: 1.5}}
  clearance: 0.5
stations:
{chr(10).join(station_lines)}
drones:
{chr(10).join(drone_lines)}
timing: {{horizon: {horizon} s, install: {install} s, refill: {refill} s, period: 1 s}}
safety: {{separation: {separation:g} m, epsilon: 0.1 m}}
objective: {{kind: {objective}, energy_weight: 0.01}}
solver: {{assignment: {{time_limit: {ranges.time_limit:g} s}}}}
export: {{firmware: {firmware}, altitude_mode: {altitude}, cruise_speed: {min(vh, 3.0):g} m/s}}
"""
    if events and ranges.events:
        text += "events:\n" + "\n".join(events) + "\n"
    bends = [abs(math.degrees(t)) for t in turns[1:]]
    params: dict[str, object] = {
        "spans": len(lengths),
        "length_m": round(total, 1),
        "span_m": f"{min(lengths):.0f}–{max(lengths):.0f}",
        "bend_deg": round(max(bends, default=0.0), 1),
        "heights_m": f"{min(heights):g}–{max(heights):g}",
        "base_spread_m": round(max(bases) - min(bases), 1),
        "wires": n_wires,
        "conductors": "flat" if conductor_lines else "default",
        "targets": count,
        "stations": n_st,
        "drones": n_dr,
        "reserve": n_res,
        "capacity": cap if not ranges.mixed_capacity else ",".join(map(str, caps)),
        "horizon_s": horizon,
        "horizon_factor": factor,
        "objective": objective,
        "firmware": firmware,
        "altitude": altitude,
        "event": bool(events) and ranges.events,
    }
    if ranges.ready:
        params["ready_s"] = ",".join(str(r) for r in ready) if any(ready) else ""
    return Generated(name, text, params)


def _fleet(
    stations: list[tuple[str, tuple[float, float], float, float]],
    separation: float,
    caps: list[int],
    ready: list[int],
    n_res: int,
    limits: tuple[float, float, float],
) -> tuple[list[str], list[str]]:
    """The drone lines (the last `n_res` reserves, drone k at station k mod n, its pad on a
    grid of the station `separation` + 1 m apart from its first corner) and the station
    lines (each box widened, when needed, to hold its pads)."""
    vh, vz, acc = limits
    step = separation + 1.0
    per_station: dict[str, int] = {}
    drone_lines = []
    for k, (c, r) in enumerate(zip(caps, ready, strict=True)):
        nm, (cx, cy), h, g = stations[k % len(stations)]
        j = per_station.get(nm, 0)
        per_station[nm] = j + 1
        per_row = max(1, int((2 * h - 2.0) // step) + 1)
        px = cx - h + 1.0 + (j % per_row) * step
        py = cy - h + 1.0 + (j // per_row) * step
        role = ", role: reserve" if k >= len(caps) - n_res else ""
        late = f", available_from: {r} s" if r else ""
        drone_lines.append(
            f"  - {{name: d{k + 1}, start: {nm}, capacity: {c}, "
            f"max_velocity: [{vh:g}, {vh:g}, {vz:g}], max_acceleration: {acc:g}, "
            f"pad: [{_fmt(px)}, {_fmt(py)}, {g + 1:g}]{role}{late}}}"
        )
    station_lines = []
    for nm, (cx, cy), h, g in stations:
        per_row = max(1, int((2 * h - 2.0) // step) + 1)
        rows = math.ceil(per_station.get(nm, 0) / per_row)
        top = h if rows <= 1 else max(h, (rows - 1) * step + 2.0 - h)
        station_lines.append(
            f"  - {{name: {nm}, min: [{_fmt(cx - h)}, {_fmt(cy - h)}, {g:g}], "
            f"max: [{_fmt(cx + h)}, {_fmt(cy + top)}, {g + 2:g}]}}"
        )
    return drone_lines, station_lines


def build_one(path: str, out: str) -> dict[str, object]:
    """Build one mission file in this process; the outcome as JSON-able data."""
    import traceback

    from missionc import api
    from missionc.diagnostics import MissionError

    start = time.perf_counter()
    try:
        result = api.build(path, out)
    except MissionError as exc:
        codes = [d.code for d in exc.diagnostics]
        return {
            "outcome": f"diag:{codes[0] if codes else '?'}",
            "codes": codes,
            "message": "; ".join(d.message for d in exc.diagnostics)[:600],
            "seconds": round(time.perf_counter() - start, 2),
        }
    except Exception:  # a traceback is a bug of the compiler: record it
        return {
            "outcome": "traceback",
            "codes": [],
            "message": traceback.format_exc()[-1500:],
            "seconds": round(time.perf_counter() - start, 2),
        }
    v = result.verdict
    ok = v is not None and v.satisfied
    return {
        "outcome": "verified" if ok else "unverified",
        "codes": [w.code for w in result.warnings],
        "message": "; ".join(result.replans)[:600],
        "robustness": None if v is None else round(v.robustness, 4),
        "seconds": round(time.perf_counter() - start, 2),
    }


def _build_in_process(g: Generated, folder: Path, out: Path, timeout: float) -> dict[str, object]:
    """Write one mission and build it in a subprocess with `timeout` seconds."""
    path = folder / f"{g.name}.yaml"
    path.write_text(g.text, encoding="utf-8")
    cmd = [sys.executable, "-m", "bench.sweep", "--one", str(path), str(out)]
    start = time.perf_counter()
    try:
        proc = subprocess.run(
            cmd,
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=Path(__file__).resolve().parent.parent,
        )
        lines = proc.stdout.strip().splitlines()
        res: dict[str, object] = (
            json.loads(lines[-1])
            if proc.returncode == 0 and lines
            else {"outcome": "traceback", "codes": [], "message": proc.stderr[-1500:]}
        )
    except subprocess.TimeoutExpired:
        res = {"outcome": "timeout", "codes": [], "message": f"over {timeout:g} s"}
    res.setdefault("seconds", round(time.perf_counter() - start, 2))
    codes = res.get("codes") or []
    outcome = str(res["outcome"])
    res["stage"] = (
        STAGES.get(str(codes[0])[2], "?")
        if outcome.startswith("diag:") and isinstance(codes, list) and codes
        else outcome
    )
    row: dict[str, object] = {"name": g.name, **g.params, **res, **hold_gaps(path)}
    print(
        f"{g.name}: {row['outcome']} {row['seconds']} s "
        f"({g.params['targets']} targets, {g.params['horizon_s']} s) {row.get('codes')}",
        flush=True,
    )
    return row


def hold_gaps(path: Path) -> dict[str, object]:
    """The smallest free space at a hold box (m) under the old boxes and the new solids
    (`bench.geometry_margins`), or nothing when the mission does not load."""
    from bench.geometry_margins import box_gap, legacy_boxes, solids
    from missionc.check.mission_file import load_mission
    from missionc.diagnostics import MissionError

    try:
        m = load_mission(path)
    except MissionError:
        return {}
    old, new = legacy_boxes(m), solids(m, conductors=True)
    return {
        "gap_old_m": round(min(box_gap(t.box, old) for t in m.targets), 3),
        "gap_new_m": round(min(box_gap(t.box, new) for t in m.targets), 3),
    }


def run_sweep(
    n: int, seed: int, timeout: float, keep: Path | None, jobs: int = 1, first: int = 0
) -> list[dict[str, object]]:
    """Generate and build `n` missions from index `first`, each in a subprocess with
    `timeout` seconds, `jobs` at a time (rows in mission order)."""
    from concurrent.futures import ThreadPoolExecutor

    with tempfile.TemporaryDirectory() as tmp:
        folder = keep or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        gens = [mission_yaml(seed, i) for i in range(first, first + n)]
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [
                pool.submit(_build_in_process, g, folder, Path(tmp) / "out" / g.name, timeout)
                for g in gens
            ]
            return [f.result() for f in futures]


def write_results(rows: list[dict[str, object]], n: int, seed: int) -> None:
    counts = Counter(str(r["outcome"]) for r in rows)
    stages = Counter(str(r.get("stage", "?")) for r in rows)
    secs = sorted(float(str(r["seconds"])) for r in rows)
    rhos = sorted(
        float(str(r["robustness"]))
        for r in rows
        if r["outcome"] == "verified" and r.get("robustness") is not None
    )
    RESULTS.mkdir(exist_ok=True)
    data = {"n": n, "seed": seed, "counts": dict(sorted(counts.items())), "missions": rows}
    (RESULTS / "sweep.json").write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    gained = [
        float(str(r["gap_new_m"])) - float(str(r["gap_old_m"])) for r in rows if "gap_new_m" in r
    ]
    lines = [
        f"# Geometry sweep: {n} generated missions (seed {seed})",
        "",
        f"`python -m bench.sweep --n {n} --seed {seed}` (see the module docstring). A build"
        " is verified by the exact verifier and its autopilot paths are re-checked.",
        "`gap`: the smallest free space at a hold box (m) with the axis-aligned 5 m boxes of"
        " the old wire model and with the turned pieces, conductors and cross-arms of the new.",
        "",
        "| outcome | count |",
        "|---|---|",
        *(f"| {k} | {v} |" for k, v in sorted(counts.items())),
        "",
        "| stage of the outcome | count |",
        "|---|---|",
        *(f"| {k} | {v} |" for k, v in sorted(stages.items())),
        "",
        f"Build time: median {secs[len(secs) // 2]:.1f} s, max {secs[-1]:.1f} s." if secs else "",
        f"Verified robustness ρ of the {len(rhos)} verified builds: min {rhos[0]:.4f} m, median "
        f"{rhos[len(rhos) // 2]:.4f} m, max {rhos[-1]:.4f} m."
        if rhos
        else "",
        f"Free space gained at the tightest hold: median {sorted(gained)[len(gained) // 2]:+.3f}"
        f" m, least {min(gained):+.3f} m, most {max(gained):+.3f} m."
        if gained
        else "",
        "",
        "| mission | spans | span m | bend ° | heights m | bases ± m | wires | conductors "
        "| targets | stations | drones | horizon s | outcome | stage | gap old | gap new | s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['name']} | {r['spans']} | {r['span_m']} | {r['bend_deg']} | {r['heights_m']} "
            f"| {r['base_spread_m']} | {r['wires']} | {r['conductors']} | {r['targets']} "
            f"| {r['stations']} | {r['drones']} | {r['horizon_s']} | {r['outcome']} "
            f"| {r.get('stage', '?')} | {r.get('gap_old_m', '–')} | {r.get('gap_new_m', '–')} "
            f"| {r['seconds']} |"
        )
    failures = [r for r in rows if r["outcome"] != "verified"]
    if failures:
        lines += ["", "## Not verified", ""]
        lines += [f"- {r['name']} ({r['outcome']}): {r.get('message', '')}" for r in failures]
    (RESULTS / "sweep.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv: list[str] | None = None) -> None:
    """`make bench` entry (30 missions, seed 1) and the command line."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("--n", type=int, default=30)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--timeout", type=float, default=600.0)
    p.add_argument("--jobs", type=int, default=1, help="builds at a time")
    p.add_argument("--first", type=int, default=0, help="index of the first mission")
    p.add_argument("--keep", type=Path, default=None, help="keep the mission files here")
    p.add_argument("--one", nargs=2, metavar=("FILE", "OUT"), help=argparse.SUPPRESS)
    args = p.parse_args([] if argv is None and __name__ != "__main__" else argv)
    if args.one:
        print(json.dumps(build_one(*args.one)))
        return
    rows = run_sweep(args.n, args.seed, args.timeout, args.keep, args.jobs, args.first)
    write_results(rows, args.n, args.seed)


if __name__ == "__main__":
    main()
