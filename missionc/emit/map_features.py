"""What a map of the build shows, in WGS84: the line, the stations, the workspace, the
targets and every sortie's autopilot path.

Input: the Mission, the Plan and the built sorties. Output: `MapFeature`s in a fixed order
(workspace, obstacles the file lists, towers, shield wires (`wire`) and phase conductors
(`conductor`), stations, targets, then the paths by drone and sortie), each a point, a line
or a closed ring of (lat_e7, lon_e7, altitude above mean sea level), with its properties;
`map.geojson` and `map.kml` are written from them.
Times are seconds on the mission clock and, with `timing.start`, wall-clock times too.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from missionc.emit.autopilot import SortieBuild
from missionc.emit.geo import to_geodetic
from missionc.emit.manifest import sortie_paths
from missionc.ir.mission import Box, Mission, ObstacleKind, Vec3
from missionc.ir.plan import Plan, Sortie
from missionc.vehicle.clock import wall_time

Coord = tuple[int, int, float]
"""lat_e7, lon_e7, altitude AMSL (m, millimetres)."""
Value = str | int | float | bool | None | list[str]


@dataclass(frozen=True, slots=True)
class MapFeature:
    """One thing on the map. `geometry` is "Point", "LineString" or "Polygon" (one closed,
    counter-clockwise ring); `drone` groups a sortie's path and targets."""

    kind: str
    name: str
    geometry: str
    coords: tuple[Coord, ...]
    properties: tuple[tuple[str, Value], ...]
    drone: str | None = None


def _coords(mission: Mission, points: list[Vec3]) -> tuple[Coord, ...]:
    lat, lon, alt = to_geodetic(mission.origin, np.asarray(points, dtype=np.float64))
    return tuple(
        (int(a), int(b), round(float(h), 3) + 0.0) for a, b, h in zip(lat, lon, alt, strict=True)
    )


def _ring(box: Box, z: float) -> list[Vec3]:
    lo, hi = box.lo, box.hi
    return [
        (lo[0], lo[1], z),
        (hi[0], lo[1], z),
        (hi[0], hi[1], z),
        (lo[0], hi[1], z),
        (lo[0], lo[1], z),
    ]


def _times(mission: Mission, prefix: str, t: float) -> list[tuple[str, Value]]:
    """`prefix` in seconds on the mission clock, and as a wall-clock time when known."""
    out: list[tuple[str, Value]] = [(prefix, round(t, 3) + 0.0)]
    wall = wall_time(mission.timing, t)
    if wall is not None:
        out.append((f"{prefix}_time", wall.isoformat(timespec="seconds")))
    return out


def _area(mission: Mission, kind: str, name: str, box: Box) -> MapFeature:
    alt = mission.origin.alt
    props: tuple[tuple[str, Value], ...] = (
        ("floor_amsl", round(alt + box.lo[2], 3) + 0.0),
        ("ceiling_amsl", round(alt + box.hi[2], 3) + 0.0),
    )
    return MapFeature(kind, name, "Polygon", _coords(mission, _ring(box, box.lo[2])), props)


def _line_features(mission: Mission) -> list[MapFeature]:
    out: list[MapFeature] = []
    if mission.powerline is None:
        return out
    for tw in mission.powerline.towers:
        props: tuple[tuple[str, Value], ...] = (
            ("height", tw.height),
            ("ground_amsl", round(mission.origin.alt + tw.base[2], 3) + 0.0),
            ("top_amsl", round(mission.origin.alt + tw.base[2] + tw.height, 3) + 0.0),
        )
        out.append(MapFeature("tower", tw.name, "Point", _coords(mission, [tw.base]), props))
    for w in mission.powerline.wires:
        kind = "conductor" if w.phase else "wire"
        out.append(MapFeature(kind, w.name, "LineString", _coords(mission, list(w.points)), ()))
    return out


def _visits(plan: Plan) -> dict[str, tuple[Sortie, float, float]]:
    return {
        v.target: (s, v.start, v.end) for dp in plan.drones for s in dp.sorties for v in s.visits
    }


def _target_features(mission: Mission, plan: Plan) -> list[MapFeature]:
    visits = _visits(plan)
    out: list[MapFeature] = []
    for t in mission.targets:
        where = t.wire_point if t.wire_point is not None else t.box.center
        props: list[tuple[str, Value]] = []
        drone = None
        if t.name in visits:
            s, start, end = visits[t.name]
            drone = s.drone
            props += [("drone", s.drone), ("sortie", s.index)]
            props += _times(mission, "install_start", start) + _times(mission, "install_end", end)
        out.append(
            MapFeature("target", t.name, "Point", _coords(mission, [where]), tuple(props), drone)
        )
    return out


def _path_features(
    mission: Mission, plan: Plan, builds: Mapping[tuple[str, int], SortieBuild]
) -> list[MapFeature]:
    sorties = {(s.drone, s.index): s for dp in plan.drones for s in dp.sorties}
    out: list[MapFeature] = []
    for (drone, k), b in sorted(builds.items()):
        s = sorties[(drone, k)]
        path = b.mission.flown
        plan_file, wpl_file = sortie_paths(drone, k)
        props: list[tuple[str, Value]] = [("drone", drone), ("sortie", k)]
        props += _times(mission, "takeoff", path.takeoff) + _times(mission, "land", path.land)
        props += [
            ("station", s.start_station),
            ("end_station", s.end_station),
            ("targets", list(s.targets)),
            ("items", len(b.mission.items)),
            ("files", [plan_file, wpl_file]),
        ]
        pts = [n.position for n in path.nodes]
        out.append(
            MapFeature(
                "autopilot_path",
                f"{drone} sortie {k}",
                "LineString",
                _coords(mission, pts),
                tuple(props),
                drone,
            )
        )
    return out


def map_features(
    mission: Mission, plan: Plan, builds: Mapping[tuple[str, int], SortieBuild]
) -> tuple[MapFeature, ...]:
    """Every feature of the map, in the order of the module docstring."""
    out = [_area(mission, "workspace", "workspace", mission.workspace)]
    out += [
        _area(mission, "obstacle", o.name, o.box)
        for o in mission.obstacles
        if o.kind is ObstacleKind.BOX
    ]
    out += _line_features(mission)
    out += [_area(mission, "station", s.name, s.box) for s in mission.stations]
    out += _target_features(mission, plan)
    out += _path_features(mission, plan, builds)
    return tuple(out)
