"""Benchmark of the review views (pictures and report) and of `missionc diff`.

- the cost of the views in real builds of the mock-up and of one span: `api.build` records
  it as `review` in `build_results.json`, next to the stages;
- matplotlib's import in a fresh process (paid once per build command);
- the views and a diff of the ten-span fixture (6 drones, ~280 targets, 45 min), on the hand
  plan of `bench_emit` (emitted, not solved).
Writes bench/results/review.json and review.md.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.bench_emit import scenario
from missionc import api
from missionc.emit import emit_artefacts
from missionc.review.build_data import read_build
from missionc.review.diff import diff_builds
from missionc.review.views import build_views
from missionc.syntax.load import load_mission

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"

IMPORT = (
    "import time; t = time.perf_counter(); import matplotlib.figure, "
    "matplotlib.backends.backend_svg; print(time.perf_counter() - t)"
)


def _fixture_builds() -> dict[str, dict[str, float]]:
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("paper_mockup", "line_1span"):
            r = api.build(ROOT / "fixtures" / f"{name}.yaml", tmp)
            total = sum(r.timings.values())
            out[name] = {
                "review_s": r.timings["review"],
                "stages_s": total,
                "review_share": r.timings["review"] / total,
                "svg_bytes": sum(
                    (r.folder / "pictures" / n).stat().st_size
                    for n in ("top.svg", "profile.svg", "timeline.svg")
                ),
                "report_bytes": (r.folder / "report.html").stat().st_size,
            }
    return out


def _ten_span() -> dict[str, float]:
    mission = load_mission(ROOT / "fixtures" / "line_10span.yaml")
    plan, traj, verdict = scenario(mission)
    files = emit_artefacts(mission, plan, traj, verdict, tool_version="bench")
    t0 = time.perf_counter()
    views = build_views(files)
    t_views = time.perf_counter() - t0
    merged = {**files, **views}
    t0 = time.perf_counter()
    b = read_build(merged, "ten-span")
    d = diff_builds(b, read_build(dict(merged), "ten-span again"))
    t_diff = time.perf_counter() - t0
    assert not d.changed
    return {
        "views_s": t_views,
        "diff_s": t_diff,
        "svg_bytes": sum(len(v) for k, v in views.items() if k.endswith(".svg")),
        "report_bytes": len(views["report.html"]),
    }


def main() -> None:
    imports = [
        float(
            subprocess.run(
                [sys.executable, "-c", IMPORT], capture_output=True, text=True, check=True
            ).stdout
        )
        for _ in range(3)
    ]
    out = {
        "matplotlib_import_s": sorted(imports)[1],
        "fixtures": _fixture_builds(),
        "line_10span_hand_plan": _ten_span(),
    }
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "review.json").write_text(json.dumps(out, indent=2, sort_keys=True) + "\n")
    lines = [
        "# Review views: cost per build",
        "",
        f"matplotlib import (fresh process, median of 3): {out['matplotlib_import_s']:.2f} s",
        "",
        "| build | pictures + report | all stages | share | SVG | report |",
        "|---|---|---|---|---|---|",
    ]
    for name, f in out["fixtures"].items():
        lines.append(
            f"| {name} | {f['review_s']:.2f} s | {f['stages_s']:.1f} s | "
            f"{100 * f['review_share']:.0f} % | {f['svg_bytes'] / 1024:.0f} KiB | "
            f"{f['report_bytes'] / 1024:.0f} KiB |"
        )
    t = out["line_10span_hand_plan"]
    lines += [
        "",
        f"line_10span (hand plan, emitted not solved): pictures + report {t['views_s']:.2f} s, "
        f"diff of the build with itself {t['diff_s']:.2f} s, SVG {t['svg_bytes'] / 1024:.0f} "
        f"KiB, report {t['report_bytes'] / 1024:.0f} KiB",
        "",
        "The mock-up's figure covers two builds' views (the nominal one and the replan of its "
        "event); the first picture of a process also pays matplotlib's import.",
        "",
    ]
    (RESULTS / "review.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
