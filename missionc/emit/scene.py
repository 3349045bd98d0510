"""The static 3D scene of the mission for Foxglove (one foxglove.SceneUpdate at t = 0).

Input: the Mission and the built sorties. Output: a JSON-ready SceneUpdate: workspace edges,
obstacles, towers and wires of the power line, targets, stations, homes, and the autopilot
path of every sortie, all in the `world` frame (local ENU metres).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from missionc.emit.autopilot import SortieBuild
from missionc.ir.mission import Box, Mission, ObstacleKind

FRAME = "world"


def stamp(t_ns: int) -> dict[str, int]:
    return {"sec": t_ns // 1_000_000_000, "nsec": t_ns % 1_000_000_000}


def _vec(p: Any) -> dict[str, float]:
    return {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])}


def _color(r: float, g: float, b: float, a: float) -> dict[str, float]:
    return {"r": r, "g": g, "b": b, "a": a}


_IDENTITY = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}


def _cube(box: Box, color: dict[str, float]) -> dict[str, object]:
    return {
        "pose": {"position": _vec(box.center), "orientation": _IDENTITY},
        "size": _vec(box.size),
        "color": color,
    }


def _entity(eid: str, **prims: object) -> dict[str, object]:
    return {
        "timestamp": stamp(0),
        "frame_id": FRAME,
        "id": eid,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": False,
        "metadata": [],
        **prims,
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


def scene(mission: Mission, builds: Mapping[tuple[str, int], SortieBuild]) -> dict[str, object]:
    """The static scene (one SceneUpdate at t = 0)."""
    ents: list[dict[str, object]] = [
        _entity(
            "workspace",
            lines=[_line(_box_edges(mission.workspace), _color(0.6, 0.6, 0.6, 1), 2, 0.05)],
        )
    ]
    obstacle_color = {
        ObstacleKind.TOWER: _color(0.5, 0.5, 0.5, 0.6),
        ObstacleKind.WIRE: _color(0.9, 0.5, 0.1, 0.35),
        ObstacleKind.BOX: _color(0.85, 0.2, 0.2, 0.5),
    }
    for o in sorted(mission.obstacles, key=lambda o: o.name):
        ents.append(_entity(f"obstacle/{o.name}", cubes=[_cube(o.box, obstacle_color[o.kind])]))
    for t in sorted(mission.targets, key=lambda t: t.name):
        ents.append(_entity(f"target/{t.name}", cubes=[_cube(t.box, _color(0.1, 0.8, 0.2, 0.5))]))
    for s in sorted(mission.stations, key=lambda s: s.name):
        ents.append(_entity(f"station/{s.name}", cubes=[_cube(s.box, _color(0.2, 0.4, 0.9, 0.4))]))
    for h in sorted(mission.homes, key=lambda h: h.name):
        ents.append(_entity(f"home/{h.name}", cubes=[_cube(h.box, _color(0.2, 0.8, 0.9, 0.3))]))
    if mission.powerline is not None:
        for tw in sorted(mission.powerline.towers, key=lambda t: t.name):
            bx, by, bz = tw.base
            fx, fy = tw.footprint
            box = Box((bx - fx / 2, by - fy / 2, bz), (bx + fx / 2, by + fy / 2, bz + tw.height))
            ents.append(_entity(f"tower/{tw.name}", cubes=[_cube(box, _color(0.4, 0.4, 0.45, 1))]))
        for w in sorted(mission.powerline.wires, key=lambda w: w.name):
            ents.append(
                _entity(
                    f"wire/{w.name}", lines=[_line(w.points, _color(0.1, 0.1, 0.1, 1), 0, 0.03)]
                )
            )
    for (drone, k), b in sorted(builds.items()):
        pts = [n.position for n in b.mission.flown.nodes]
        ents.append(
            _entity(
                f"autopilot/{drone}/sortie-{k}",
                lines=[_line(pts, _color(0.9, 0.8, 0.1, 1), 0, 0.04)],
                metadata=[{"key": "items", "value": str(len(b.mission.items))}],
            )
        )
    return {"deletions": [], "entities": ents}
