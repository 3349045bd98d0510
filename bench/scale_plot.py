"""The scaling plot: wall time of each stage against the number of targets, as SVG.

Input: the benchmark results that exist in bench/results/ — scale.json (`missionc build`
processes: stage times of their serial builds), trajectory.json (assign, optimise and verify
of its missions), assign.json (the assignment on straight lines) and monolithic.json (the
monolithic MILP's solve time and our assign + optimise of the same files). Output:
bench/results/scale.svg, log-log, one colour per stage, one marker per source; only measured
points (a solve stopped by its time limit is drawn hollow: its time is a lower bound).
Deterministic bytes: a fixed `svg.hashsalt` and no date. `python -m bench.scale_plot` redraws it.
"""

from __future__ import annotations

import io
import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

RESULTS = Path(__file__).resolve().parent / "results"
STAGES = ("assign", "optimise", "verify", "emit", "monolithic MILP")
COLOURS = {
    "assign": "#1f77b4",
    "optimise": "#ff7f0e",
    "verify": "#2ca02c",
    "emit": "#d62728",
    "monolithic MILP": "#000000",
}
MARKERS = {"scale": "o", "trajectory": "s", "assign": "^", "monolithic": "D"}


@dataclass(frozen=True, slots=True)
class Point:
    """One measured time: `stage` of a run of `source` on a mission of `targets` targets."""

    source: str
    stage: str
    targets: int
    seconds: float
    complete: bool = True  # False: stopped at a time limit (the time is a lower bound)


def _read(name: str, results: Path) -> Any:
    path = results / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else None


def _scale_targets(part: str) -> int | None:
    """How many targets the line of a scale.json part has (its mission, regenerated)."""
    from bench import bench_scale
    from missionc.check.mission_file import load_mission
    from missionc.generate import line_mission

    if part == "generated":
        return int(line_mission(bench_scale.GENERATED).targets)
    if part == "line":
        return len(load_mission(bench_scale.FIXTURE).targets)
    return None


def points(results: Path = RESULTS) -> list[Point]:
    """Every measured stage time in the result files that exist."""
    out: list[Point] = []
    scale = _read("scale", results)
    for part in ("line", "generated"):
        rows = (scale or {}).get(part, {}).get("rows", [])
        serial = next((r for r in rows if r.get("case") == "serial" and "timings_s" in r), None)
        n = _scale_targets(part) if serial else None
        if serial and n:
            for stage in STAGES[:4]:
                if stage in serial["timings_s"]:
                    out.append(Point("scale", stage, n, float(serial["timings_s"][stage])))
    for data in (_read("trajectory", results) or {}).values():
        run = data.get("epigraph_w0.01") or {}
        out.append(Point("trajectory", "assign", int(data["targets"]), float(data["assign_s"])))
        if "optimise_s" in run:
            out.append(Point("trajectory", "optimise", int(data["targets"]), run["optimise_s"]))
        if "verify_s" in run:
            out.append(Point("trajectory", "verify", int(data["targets"]), run["verify_s"]))
    for row in _read("assign", results) or []:
        done = row.get("status") != "time_limit"
        out.append(Point("assign", "assign", int(row["targets"]), float(row["seconds"]), done))
    for case in (_read("monolithic", results) or {}).get("cases", []):
        n, milp, ours = int(case["targets"]), case["milp"], case["ours"]
        done = milp["status"] == "Optimal"
        out.append(Point("monolithic", "monolithic MILP", n, float(milp["solve_s"]), done))
        for stage in ("assign", "optimise"):
            if f"{stage}_s" in ours:
                out.append(Point("monolithic", stage, n, float(ours[f"{stage}_s"])))
    return out


def _series(pts: list[Point]) -> Iterator[tuple[str, str, list[Point]]]:
    keys = sorted({(p.stage, p.source) for p in pts}, key=lambda k: (STAGES.index(k[0]), k[1]))
    for stage, source in keys:
        yield (
            stage,
            source,
            sorted(
                (p for p in pts if (p.stage, p.source) == (stage, source)),
                key=lambda p: (p.targets, p.seconds),
            ),
        )


def figure(pts: list[Point]) -> Any:
    """The matplotlib Figure of `pts`."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.5, 5.5), layout="constrained")
    ax = fig.add_subplot()
    for stage, source, series in _series(pts):
        colour, marker = COLOURS[stage], MARKERS[source]
        xs = [p.targets for p in series]
        ys = [max(p.seconds, 1e-3) for p in series]
        ax.plot(xs, ys, color=colour, linewidth=0.8, alpha=0.6)
        for p, y in zip(series, ys, strict=True):
            face = colour if p.complete else "none"
            ax.plot(
                [p.targets],
                [y],
                marker=marker,
                color=colour,
                markerfacecolor=face,
                linestyle="none",
                markersize=6,
            )
    for stage in STAGES:
        if any(p.stage == stage for p in pts):
            ax.plot([], [], color=COLOURS[stage], label=stage)
    for source, marker in MARKERS.items():
        if any(p.source == source for p in pts):
            ax.plot([], [], marker=marker, color="grey", linestyle="none", label=f"{source}.json")
    if any(not p.complete for p in pts):
        ax.plot(
            [],
            [],
            marker="o",
            color="grey",
            markerfacecolor="none",
            linestyle="none",
            label="stopped at a time limit",
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("targets (diverters)")
    ax.set_ylabel("wall time, s")
    ax.set_title("Stage time against targets (bench/results/*.json)")
    ax.grid(True, which="both", linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def svg(pts: list[Point]) -> bytes:
    """The plot of `pts` as SVG bytes (the same points give the same bytes)."""
    from matplotlib import rcParams

    rcParams["svg.hashsalt"] = "missionc-scale"
    rcParams["svg.fonttype"] = "none"
    fig = figure(pts)
    buf = io.BytesIO()
    fig.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue()


def main(results: Path = RESULTS) -> Path:
    """Draw bench/results/scale.svg from the result files that exist."""
    out = results / "scale.svg"
    out.write_bytes(svg(points(results)))
    return out


if __name__ == "__main__":
    print(main())
