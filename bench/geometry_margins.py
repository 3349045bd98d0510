"""Free space at the hold boxes: the wire model of missionc against the boxes it replaced.

Input: mission files (`python -m bench.geometry_margins [FILE ...]`, default the fixtures,
the regression lines of tests/geometry/data and generated bent and sloped lines). Output:
bench/results/geometry_margins.md and .json: per mission and per model, over every hold box
- `gap`: how far the hold box stays from the nearest wire or tower obstacle (the smallest
  outside margin over the box, m; what a drone at the box's floor keeps);
- `room`: the best margin a drone can keep while holding (`missionc.check.feasibility.
  hold_room`: ε inside the box, ε + the path tolerance from the obstacles; capped by half
  the box's height), and how many holds leave less than ε.
Models, on the same wires: `boxes` the axis-aligned bounding box of every 5 m chord of a
shield wire and of every turned tower (the model before the wire was modelled as it hangs,
which had no conductors), `solids` missionc's obstacles (wire pieces turned in their chord's
frame, towers along their axis; conductors and cross-arms kept out to compare like with
like, then `solids+conductors` with them), and `capsules` the exact tube of radius
`clearance` around each wire (the reference no box model can beat).
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from statistics import median

import numpy as np
from numpy.typing import NDArray

from missionc.check.feasibility import ObstacleIndex, hold_room
from missionc.check.mission_file import load_mission
from missionc.ir.mission import Box, Mission, Obstacle, ObstacleKind
from missionc.ir.solid import outside_margin
from missionc.vehicle.autopilot_path import autopilot_margin

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
FloatArray = NDArray[np.float64]
DEFAULT = [
    ROOT / "fixtures" / "line_1span.yaml",
    ROOT / "fixtures" / "line_10span.yaml",
    ROOT / "fixtures" / "paper_mockup.yaml",
    ROOT / "fixtures" / "line_geo.yaml",
    ROOT / "tests" / "geometry" / "data" / "bent_two_wire.yaml",
    ROOT / "tests" / "geometry" / "data" / "rising_ground.yaml",
    ROOT / "tests" / "geometry" / "data" / "sloped_span.yaml",
]
GRID = 9
"""Points per axis of the hold box where `gap` is evaluated."""


def clearance_of(mission: Mission) -> float:
    """The shield wires' clearance: how far the tower obstacle reaches beyond its footprint."""
    assert mission.powerline is not None
    ob = next(o for o in mission.obstacles if o.kind is ObstacleKind.TOWER)
    tw = next(t for t in mission.powerline.towers if t.name == ob.name)
    return round((ob.solid.hi[2] - ob.solid.lo[2]) - tw.height, 6)


def legacy_boxes(mission: Mission) -> list[Obstacle]:
    """The axis-aligned model on the same wires: each 5 m chord of a shield wire and each
    turned tower bounded by an axis-aligned box, grown by the clearance."""
    assert mission.powerline is not None
    c = clearance_of(mission)
    out = []
    for o in mission.obstacles:
        if o.kind is ObstacleKind.TOWER:
            tw = next(t for t in mission.powerline.towers if t.name == o.name)
            u = o.solid.axes[0]
            hx = abs(u[0]) * tw.footprint[0] / 2 + abs(u[1]) * tw.footprint[1] / 2 + c
            hy = abs(u[1]) * tw.footprint[0] / 2 + abs(u[0]) * tw.footprint[1] / 2 + c
            bx, by, bz = tw.base
            out.append(
                Obstacle(
                    o.name,
                    Box((bx - hx, by - hy, bz), (bx + hx, by + hy, bz + tw.height + c)),
                    ObstacleKind.TOWER,
                )
            )
    for w in mission.powerline.wires:
        if w.phase:
            continue
        for k, (a, b) in enumerate(zip(w.points[:-1], w.points[1:], strict=True)):
            lo = (min(a[0], b[0]) - c, min(a[1], b[1]) - c, min(a[2], b[2]) - c)
            hi = (max(a[0], b[0]) + c, max(a[1], b[1]) + c, max(a[2], b[2]) + c)
            out.append(Obstacle(f"{w.name}_b{k}", Box(lo, hi), ObstacleKind.WIRE))
    return out


def solids(mission: Mission, conductors: bool) -> list[Obstacle]:
    keep = {ObstacleKind.TOWER, ObstacleKind.WIRE, ObstacleKind.BOX}
    if conductors:
        keep |= {ObstacleKind.CONDUCTOR, ObstacleKind.CROSSARM, ObstacleKind.GROUND}
    return [o for o in mission.obstacles if o.kind in keep]


def _grid(box: Box) -> FloatArray:
    g = np.linspace(0.0, 1.0, GRID)
    axes = [box.lo[i] + g * (box.hi[i] - box.lo[i]) for i in range(3)]
    return np.stack(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T


def _near(box: Box, obstacles: Sequence[Obstacle], reach: float = 8.0) -> list[Obstacle]:
    return ObstacleIndex(obstacles).near(box, reach)


def box_gap(box: Box, obstacles: Sequence[Obstacle]) -> float:
    """The smallest outside margin of the obstacles over the hold box (grid)."""
    pts = _grid(box)
    near = _near(box, obstacles)
    if not near:
        return math.inf
    return float(min(outside_margin(o.solid, pts).min() for o in near))


def _segment_distance(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance [K] from points to the segments a→b [S, 3] (the nearest)."""
    d = b - a
    t = np.clip(
        np.einsum("ksj,sj->ks", p[:, None, :] - a[None], d) / np.maximum(np.sum(d * d, 1), 1e-12),
        0.0,
        1.0,
    )
    closest = a[None] + t[:, :, None] * d[None]
    out: FloatArray = np.linalg.norm(p[:, None, :] - closest, axis=2).min(axis=1)
    return out


def capsule_gap(mission: Mission, box: Box) -> float:
    """`box_gap` against the exact tube of radius `clearance` around the shield wires (and
    the turned towers)."""
    assert mission.powerline is not None
    c = clearance_of(mission)
    pts = _grid(box)
    best = math.inf
    centre = np.asarray(box.center)
    for w in mission.powerline.wires:
        if w.phase:
            continue
        p = np.asarray(w.points)
        near = np.linalg.norm(p - centre[None, :], axis=1) < 20.0
        idx = np.flatnonzero(near[:-1] | near[1:])
        if idx.size:
            best = min(best, float((_segment_distance(pts, p[idx], p[idx + 1]) - c).min()))
    towers = [o for o in mission.obstacles if o.kind is ObstacleKind.TOWER]
    return min(best, box_gap(box, towers))


@dataclass(frozen=True)
class Model:
    name: str
    gaps: list[float]
    rooms: list[float]


def measure(mission: Mission) -> list[Model]:
    """Gap and room of every hold box under each model (module docstring)."""
    tol = autopilot_margin(mission)
    models = {
        "boxes": legacy_boxes(mission),
        "solids": solids(mission, conductors=False),
        "solids+conductors": solids(mission, conductors=True),
    }
    out = []
    for name, obstacles in models.items():
        index = ObstacleIndex(obstacles)
        gaps = [box_gap(t.box, obstacles) for t in mission.targets]
        rooms = [hold_room(t.box, mission.workspace, index, tol).low for t in mission.targets]
        out.append(Model(name, gaps, rooms))
    out.append(Model("capsules", [capsule_gap(mission, t.box) for t in mission.targets], []))
    return out


def _stats(xs: list[float]) -> tuple[float, float]:
    return (min(xs), median(xs)) if xs else (math.nan, math.nan)


def rows_of(name: str, mission: Mission, models: list[Model]) -> list[dict[str, object]]:
    eps = mission.safety.epsilon
    rows = []
    for m in models:
        g_min, g_med = _stats(m.gaps)
        r_min, r_med = _stats(m.rooms)
        rows.append(
            {
                "mission": name,
                "model": m.name,
                "holds": len(m.gaps),
                "gap_min": round(g_min, 3),
                "gap_median": round(g_med, 3),
                "room_min": None if not m.rooms else round(r_min, 3),
                "room_median": None if not m.rooms else round(r_med, 3),
                "no_room": None if not m.rooms else sum(r < eps for r in m.rooms),
            }
        )
    return rows


def generated_lines() -> list[tuple[str, str]]:
    """Bent and sloped lines of the geometry sweep (bench/sweep.py), as (name, text)."""
    from bench.sweep import mission_yaml

    out = []
    for i in range(30):
        g = mission_yaml(1, i)
        p = g.params
        if p.get("bend_deg", 0) or p.get("base_spread_m", 0):
            out.append((g.name, g.text))
        if len(out) >= 8:
            break
    return out


def main(argv: Sequence[str] | None = None) -> None:
    files = [Path(a) for a in (argv if argv is not None else sys.argv[1:])] or DEFAULT
    rows: list[dict[str, object]] = []
    for f in files:
        m = load_mission(f)
        rows += rows_of(f.stem, m, measure(m))
    if not (argv if argv is not None else sys.argv[1:]):
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            for name, text in generated_lines():
                path = Path(tmp) / f"{name}.yaml"
                path.write_text(text, encoding="utf-8")
                m = load_mission(path)
                rows += rows_of(name, m, measure(m))
    write(rows)


def write(rows: list[dict[str, object]]) -> None:
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "geometry_margins.json").write_text(
        json.dumps(rows, indent=2) + "\n", encoding="utf-8"
    )
    lines = [
        "# Free space at the hold boxes (`python -m bench.geometry_margins`)",
        "",
        "`gap`: the smallest outside margin of the obstacles over a hold box (m); `room`: the",
        "best margin a drone keeps while holding (ε inside the box, ε + path tolerance from the",
        "obstacles; at most half the box's height); `no room`: holds with room below ε.",
        "`boxes`: axis-aligned boxes of 5 m chords (the model this replaces); `solids`: the",
        "turned wire pieces and towers; `+conductors`: with conductors and cross-arms;",
        "`capsules`: the exact clearance tube (reference).",
        "",
        "| mission | model | holds | gap min | gap median | room min | room median | no room |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        cells = [r[k] for k in ("mission", "model", "holds", "gap_min", "gap_median")]
        cells += ["–" if r[k] is None else r[k] for k in ("room_min", "room_median", "no_room")]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    (RESULTS / "geometry_margins.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
