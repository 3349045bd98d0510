"""Benchmark of `missionc check` at its limits: how long the largest inputs it accepts take,
and how long it takes to refuse those beyond (the limits are in `missionc/syntax/limits.py`).

Each case is a mission text just within a limit (it checks, or ends in the diagnostics a real
mistake would give) or far beyond it (an alias bomb, a file nested thousands deep, a spacing
of a micrometre: it ends in MC107, MC108 or MC240). Writes bench/results/limits.json and
limits.md: the seconds and peak memory of each check, in this process, best of 3.
"""

from __future__ import annotations

import json
import resource
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

from missionc.check.mission_file import load_mission_text
from missionc.diagnostics import MissionError
from missionc.syntax import limits

ROOT = Path(__file__).resolve().parents[1]
RESULTS = Path(__file__).resolve().parent / "results"
SMALL = (ROOT / "tests" / "build" / "data" / "small.yaml").read_text(encoding="utf-8")


def _line(spans: int, spacing: str = "10 m") -> str:
    """A straight line of `spans` 300 m spans (28 diverters each at 10 m) and two drones."""
    towers = "\n".join(
        f"    - {{name: tw{i}, position: [{300 * i}, 0], height: 40, footprint: [4, 4]}}"
        for i in range(spans + 1)
    )
    return f"""mission: line{spans}
origin: {{lat: 50.85, lon: 4.35, alt: 60.0}}
workspace: {{min: [-20, -60, 0], max: [{300 * spans + 20}, 20, 60]}}
powerline:
  towers:
{towers}
  wires: [{{name: sw, sag: 3}}]
  spacing: {spacing}
  keep_clear: 10 m
  hold: {{size: [1.0, 1.0, 0.8], above: 1.5}}
stations:
  - {{name: rs1, min: [70, -46, 0], max: [82, -34, 2]}}
drones:
  - {{name: d1, start: rs1, capacity: 5, max_velocity: [3, 3, 2], max_acceleration: 2}}
timing: {{horizon: 2 h, install: 5 s, refill: 10 s}}
safety: {{separation: 5 m, epsilon: 0.1 m}}
"""


def _drones(n: int) -> str:
    """The small mission flown by `n` drones from an apron of pads 1.1 m apart (in rows of
    ten, more than the separation)."""
    rows = "".join(
        f"  - {{name: d{i}, start: apron, capacity: 2, max_velocity: 2, max_acceleration: 1,"
        f" pad: [{-8.5 + 1.1 * (i % 10):.2f}, {-28.5 - 1.1 * (i // 10):.2f}, 0.5]}}\n"
        for i in range(n)
    )
    low = -30 - 1.1 * (n // 10)
    head, tail = SMALL.split("drones:\n")
    head = head.replace("min: [-10, -20, 0]", f"min: [-10, {low - 1:.1f}, 0]")
    apron = f"  - {{name: apron, min: [-9, {low:.1f}, 0], max: [3, -27, 1]}}\n"
    head = head.replace("stations:\n", "stations:\n" + apron)
    return head + "drones:\n" + rows + "timing:" + tail.split("timing:")[1]


def _bomb() -> str:
    text = "x:\n  a0: &a0 [x, x, x, x, x, x, x, x, x]\n"
    for i in range(1, 10):
        text += f"  a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]\n"
    return text + SMALL


def _formula(n: int) -> str:
    f = " and ".join(["z(d1) <= 13"] * n)
    return SMALL + f'requirements:\n  - {{name: r, formula: "always[0, T] ({f})"}}\n'


def _longest_formula() -> str:
    """The longest and-chain within `limits.MAX_FORMULA_LENGTH` characters."""
    n = (limits.MAX_FORMULA_LENGTH - len("always[0, T] ()") + 5) // len("z(d1) <= 13 and ")
    return _formula(n)


CASES: dict[str, Callable[[], str]] = {
    "the small mission": lambda: SMALL,
    "40-span line (1,120 targets)": lambda: _line(40),
    "350-span line (9,800 targets, 21,350 obstacles)": lambda: _line(350),
    "100 drones": lambda: _drones(limits.MAX_DRONES),
    "the longest formula (an and-chain of 249 atoms)": _longest_formula,
    f"{limits.MAX_YAML_NODES // 2 - 200:,} unknown keys": lambda: (
        SMALL + "".join(f"k{i}: 0\n" for i in range(limits.MAX_YAML_NODES // 2 - 200))
    ),
    "beyond: alias bomb (9^10 values)": _bomb,
    "beyond: lists nested 100,000 deep": lambda: (
        SMALL + "description: " + "[" * 100_000 + "]" * 100_000 + "\n"
    ),
    "beyond: 2,000 drones": lambda: _drones(2000),
    "beyond: spacing 1e-6 m": lambda: _line(2, "1e-6"),
    "beyond: 1,000 nested `not`": lambda: (
        SMALL + 'requirements:\n  - {name: r, formula: "' + "not " * 990 + 'z(d1) <= 3"}\n'
    ),
}


def _check(text: str) -> str:
    try:
        load_mission_text(text, "bench.yaml")
        return "checks"
    except MissionError as exc:
        return ", ".join(sorted({d.code for d in exc.diagnostics}))


def main() -> None:
    rows = []
    for name, make in CASES.items():
        text = make()
        best = float("inf")
        for _ in range(3):
            start = time.perf_counter()
            outcome = _check(text)
            best = min(best, time.perf_counter() - start)
        tracemalloc.start()
        _check(text)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        rows.append(
            {
                "case": name,
                "bytes": len(text.encode()),
                "outcome": outcome,
                "seconds": round(best, 3),
                "peak_mb": round(peak / 2**20, 1),
            }
        )
        print(f"{name:52} {outcome:14} {best:7.3f} s {peak / 2**20:7.1f} MB", flush=True)
    RESULTS.mkdir(exist_ok=True)
    doc = {
        "rss_max_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "cases": rows,
    }
    (RESULTS / "limits.json").write_text(json.dumps(doc, indent=2) + "\n")
    lines = [
        "# `missionc check` at its limits (`python -m bench.run limits`)",
        "",
        "| case | bytes | outcome | seconds (best of 3) | peak MB (traced) |",
        "|---|---:|---|---:|---:|",
        *(
            f"| {r['case']} | {r['bytes']:,} | {r['outcome']} | {r['seconds']:.3f} | "
            f"{r['peak_mb']:.1f} |"
            for r in rows
        ),
        "",
    ]
    (RESULTS / "limits.md").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
