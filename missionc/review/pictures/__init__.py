"""Pictures of a build, written into `pictures/` by every build and drawn by `missionc diff
--plot` for an old and a new build on the same axes.

Input: `BuildData` (one build, or two). Output: {file name: SVG bytes}: `top.svg` (top
view), `profile.svg` (altitude along the line), `timeline.svg` (sorties per drone).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from missionc.review.build_data import BuildData
from missionc.review.pictures.profile import draw_profile
from missionc.review.pictures.style import Look, drone_colours, figure, svg_bytes
from missionc.review.pictures.timeline import draw_timeline
from missionc.review.pictures.top_view import draw_top_view

Drawer = Callable[[Any, list[tuple[BuildData, Look]], dict[str, str]], None]

PICTURES: tuple[tuple[str, Drawer], ...] = (
    ("top.svg", draw_top_view),
    ("profile.svg", draw_profile),
    ("timeline.svg", draw_timeline),
)


def _size(name: str, b: BuildData, n_drones: int) -> tuple[float, float]:
    if name == "timeline.svg":
        return 10.0, 1.4 + 0.45 * n_drones
    if name == "profile.svg":
        return 10.0, 4.0
    ws = b.scene.workspace
    if ws is None:
        return 8.0, 6.0
    w, h = ws.hi[0] - ws.lo[0], ws.hi[1] - ws.lo[1]
    ratio = min(max(h / w if w > 0 else 1.0, 0.25), 1.5) if math.isfinite(h / max(w, 1e-9)) else 1.0
    return 10.0, 1.2 + 8.8 * ratio


def _render(builds: list[tuple[BuildData, Look]]) -> dict[str, bytes]:
    names = {d.drone for b, _ in builds for d in b.trajectory.drones}
    colours = drone_colours(names)
    out: dict[str, bytes] = {}
    for name, draw in PICTURES:
        with figure(*_size(name, builds[-1][0], len(names))) as fig:
            draw(fig, builds, colours)
            out[name] = svg_bytes(fig)
    return out


def build_pictures(b: BuildData) -> dict[str, bytes]:
    """The pictures of one build."""
    return _render([(b, Look("new"))])


def comparison_pictures(old: BuildData, new: BuildData) -> dict[str, bytes]:
    """The pictures of two builds on the same axes: old dashed and faded, new solid."""
    return _render([(old, Look("old")), (new, Look("new"))])
