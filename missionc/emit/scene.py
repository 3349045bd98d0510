"""The static 3D scene of the mission for Foxglove (one foxglove.SceneUpdate at t = 0).

Input: the Mission and the built sorties. Output: a JSON-ready SceneUpdate: workspace edges,
obstacles (turned as their solids are: wire and conductor pieces, towers, cross-arms, the
ground under a span), towers and wires (shield wires and phase conductors) of the power
line, targets, stations, homes, and the autopilot path of every sortie, all in the `world`
frame (local ENU metres), with text labels (tower, station and target names, each sortie at
its take-off).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from missionc.emit.autopilot import SortieBuild
from missionc.ir.mission import Box, Mission, ObstacleKind, OrientedBox, Tower, Vec3

FRAME = "world"


def stamp(t_ns: int) -> dict[str, int]:
    return {"sec": t_ns // 1_000_000_000, "nsec": t_ns % 1_000_000_000}


def _vec(p: Any) -> dict[str, float]:
    return {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])}


def _color(r: float, g: float, b: float, a: float) -> dict[str, float]:
    return {"r": r, "g": g, "b": b, "a": a}


_IDENTITY = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}


def quaternion(axes: tuple[Vec3, Vec3, Vec3]) -> dict[str, float]:
    """The orientation of a box whose own axes are the rows of R, as a unit quaternion
    (x, y, z, w) rotating the box's frame into the world's: the matrix M = Rᵀ."""
    m = [[axes[j][i] for j in range(3)] for i in range(3)]  # M[i][j] = R[j][i]
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = (s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s)
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = ((m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = ((m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4, (m[1][0] - m[0][1]) / s)
    if q[3] < 0:
        q = (-q[0], -q[1], -q[2], -q[3])
    return {"x": q[0], "y": q[1], "z": q[2], "w": q[3]}


def quaternion_matrix(q: Mapping[str, float]) -> list[list[float]]:
    """The rotation matrix of a unit quaternion {x, y, z, w} (columns: the box's axes)."""
    x, y, z, w = q["x"], q["y"], q["z"], q["w"]
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]


def _cube(box: Box, color: dict[str, float]) -> dict[str, object]:
    return {
        "pose": {"position": _vec(box.center), "orientation": _IDENTITY},
        "size": _vec(box.size),
        "color": color,
    }


def _solid_cube(solid: OrientedBox, color: dict[str, float]) -> dict[str, object]:
    """A cube turned as the solid is (an aligned solid is the plain box)."""
    if solid.aligned:
        return _cube(Box(solid.lo, solid.hi), color)
    size = tuple(b - a for a, b in zip(solid.lo, solid.hi, strict=True))
    return {
        "pose": {"position": _vec(solid.center), "orientation": quaternion(solid.axes)},
        "size": _vec(size),
        "color": color,
    }


PRIMITIVES = ("arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models")
"""The primitive lists of a foxglove.SceneEntity: every entity carries all of them."""


def _entity(eid: str, t0: int = 0, **prims: object) -> dict[str, object]:
    return {
        "timestamp": stamp(t0),
        "frame_id": FRAME,
        "id": eid,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": False,
        "metadata": [],
        **{p: [] for p in PRIMITIVES},
        **prims,
    }


def _labelled_box(
    eid: str, name: str, box: Box, color: dict[str, float], lift: float, size: float, t0: int
) -> dict[str, object]:
    """Entity `eid`: the box and its name, `lift` metres above it, `size` on screen."""
    above = (box.center[0], box.center[1], box.hi[2] + lift)
    return _entity(eid, t0, cubes=[_cube(box, color)], texts=[_text(above, name, size)])


def _text(p: Any, text: str, size: float = 14.0) -> dict[str, object]:
    """A label that faces the camera at a fixed size on screen."""
    return {
        "pose": {"position": _vec(p), "orientation": _IDENTITY},
        "billboard": True,
        "font_size": size,
        "scale_invariant": True,
        "color": _color(1.0, 1.0, 1.0, 1.0),
        "text": text,
    }


def _line(points: Any, color: dict[str, float], kind: int, thickness: float) -> dict[str, object]:
    return {
        "type": kind,
        "pose": {"position": _vec((0, 0, 0)), "orientation": _IDENTITY},
        "thickness": thickness,
        "scale_invariant": False,
        "points": [_vec(p) for p in points],
        "color": color,
        "colors": [],
        "indices": [],
    }


def _box_edges(box: Box) -> list[tuple[float, float, float]]:
    lo, hi = box.lo, box.hi
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    pts: list[tuple[float, float, float]] = []
    for i, a in enumerate(corners):
        for b in corners[i + 1 :]:
            if sum(1 for u, v in zip(a, b, strict=True) if u != v) == 1:
                pts.extend((a, b))
    return pts


def _tower_solid(tw: Tower, axes: tuple[Vec3, Vec3, Vec3] | None) -> OrientedBox:
    """The tower from its base to its top, footprint [along, across], turned as its
    obstacle is (axis-aligned when it is not turned)."""
    bx, by, bz = tw.base
    fx, fy = tw.footprint
    if axes is None:
        return OrientedBox.axis_aligned(
            (bx - fx / 2, by - fy / 2, bz), (bx + fx / 2, by + fy / 2, bz + tw.height)
        )
    c = (bx, by, bz + tw.height / 2)
    q = [sum(a[j] * c[j] for j in range(3)) for a in axes]
    half = (fx / 2, fy / 2, tw.height / 2)
    lo = (q[0] - half[0], q[1] - half[1], q[2] - half[2])
    hi = (q[0] + half[0], q[1] + half[1], q[2] + half[2])
    return OrientedBox(axes, lo, hi)


def scene(
    mission: Mission, builds: Mapping[tuple[str, int], SortieBuild], t0: int = 0
) -> dict[str, object]:
    """The static scene (one SceneUpdate at t = 0, log time `t0`), with text labels on the
    towers, the stations, the targets and the start of each sortie's path."""
    ents: list[dict[str, object]] = [
        _entity(
            "workspace",
            t0,
            lines=[_line(_box_edges(mission.workspace), _color(0.6, 0.6, 0.6, 1), 2, 0.05)],
        )
    ]
    obstacle_color = {
        ObstacleKind.TOWER: _color(0.5, 0.5, 0.5, 0.6),
        ObstacleKind.WIRE: _color(0.9, 0.5, 0.1, 0.35),
        ObstacleKind.CONDUCTOR: _color(0.95, 0.15, 0.1, 0.25),
        ObstacleKind.CROSSARM: _color(0.45, 0.45, 0.5, 0.6),
        ObstacleKind.GROUND: _color(0.45, 0.35, 0.2, 0.3),
        ObstacleKind.BOX: _color(0.85, 0.2, 0.2, 0.5),
    }
    for o in sorted(mission.obstacles, key=lambda o: o.name):
        cube = _solid_cube(o.solid, obstacle_color[o.kind])
        ents.append(
            _entity(
                f"obstacle/{o.name}",
                t0,
                cubes=[cube],
                metadata=[{"key": "kind", "value": o.kind.value}],
            )
        )
    green, blue, cyan = (
        _color(0.1, 0.8, 0.2, 0.5),
        _color(0.2, 0.4, 0.9, 0.4),
        _color(0.2, 0.8, 0.9, 0.3),
    )
    for t in sorted(mission.targets, key=lambda t: t.name):
        ents.append(_labelled_box(f"target/{t.name}", t.name, t.box, green, 0.3, 10.0, t0))
    for st in sorted(mission.stations, key=lambda s: s.name):
        ents.append(_labelled_box(f"station/{st.name}", st.name, st.box, blue, 1.0, 14.0, t0))
    for h in sorted(mission.homes, key=lambda h: h.name):
        ents.append(_labelled_box(f"home/{h.name}", h.name, h.box, cyan, 1.0, 14.0, t0))
    if mission.powerline is not None:
        turned = {o.name: o.solid.axes for o in mission.obstacles if o.shape is not None}
        for tw in sorted(mission.powerline.towers, key=lambda t: t.name):
            bx, by, bz = tw.base
            solid = _tower_solid(tw, turned.get(tw.name))
            ents.append(
                _entity(
                    f"tower/{tw.name}",
                    t0,
                    cubes=[_solid_cube(solid, _color(0.4, 0.4, 0.45, 1))],
                    texts=[_text((bx, by, bz + tw.height + 2.0), tw.name, 16.0)],
                )
            )
        for w in sorted(mission.powerline.wires, key=lambda w: w.name):
            color = _color(0.7, 0.1, 0.1, 1) if w.phase else _color(0.1, 0.1, 0.1, 1)
            ents.append(
                _entity(
                    f"wire/{w.name}",
                    t0,
                    lines=[_line(w.points, color, 0, 0.03)],
                    metadata=[{"key": "kind", "value": "conductor" if w.phase else "shield"}],
                )
            )
    for (drone, k), b in sorted(builds.items()):
        pts = [n.position for n in b.mission.flown.nodes]
        ents.append(
            _entity(
                f"autopilot/{drone}/sortie-{k}",
                t0,
                lines=[_line(pts, _color(0.9, 0.8, 0.1, 1), 0, 0.04)],
                texts=[_text(pts[1], f"{drone} sortie {k}", 12.0)],
                metadata=[{"key": "items", "value": str(len(b.mission.items))}],
            )
        )
    return {"deletions": [], "entities": ents}
