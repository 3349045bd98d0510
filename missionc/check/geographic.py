"""Geographic input: towers, stations and pads by WGS84 latitude and longitude, the origin
they default to, a workspace around them, and the latitude pasted into a metre field.

Input: the mission data of a tower, a station or a pad (or a `CsvTower`), the origin, and
the checker (`Checker`: quantities, spans, the sink). Output: positions and boxes in the
local east-north-up frame (`missionc.geodesy`: east and north from pymap3d, up the altitude
above the origin's), or diagnostics: MC102 (a field a form needs, or two forms mixed), MC230
(metres that look like the origin's latitude and longitude), MC234 (a point too far from
the origin for a local frame).

A tower's ground altitude is the `up` of its base (the third element of `position`); a
station by latitude and longitude is a box of `size` centred there, standing on its ground.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from missionc import geodesy
from missionc.check.towers_csv import CsvTower
from missionc.diagnostics import DiagnosticSink
from missionc.ir.mission import Box, Origin, Vec3
from missionc.ir.span import Span
from missionc.syntax.units import Dim
from missionc.syntax.yaml_source import Path

MAX_DISTANCE = 50_000.0
"""m: how far from the origin a surveyed point may be. The local frame has flat-earth
heights: 50 km away the ground curves about 200 m below it, and a line that long is several
missions anyway."""
DEGREE_MATCH = 0.1
"""Degrees: metres this close to the origin's latitude and longitude were pasted degrees."""

GEO_KEYS = ("lat", "lon")


class Checker(Protocol):
    """What the geographic checks need of the checking context."""

    sink: DiagnosticSink

    def q(self, value: Any, dim: Dim, path: Path, default: float | None = None) -> float: ...

    def span(self, path: Path) -> Span: ...


def is_geographic(d: dict[str, Any]) -> bool:
    """Whether a tower, station or pad mapping is given by latitude and longitude."""
    return any(k in d for k in GEO_KEYS)


def default_origin(
    c: Checker, data: dict[str, Any], first: tuple[float, float, float] | None
) -> Origin | None:
    """The `origin` of the file, or the first tower's base (lat, lon, ground) when the
    towers are surveyed; MC102 when neither."""
    o = data.get("origin")
    if o is not None:
        return Origin(
            float(o["lat"]), float(o["lon"]), c.q(o["alt"], Dim.LENGTH, ("origin", "alt"))
        )
    if first is not None:
        return Origin(*first)
    if c.sink.has_errors:  # the tower CSV the origin would come from failed: said already
        return None
    c.sink.error(
        "MC102",
        "missing field `origin` in the mission",
        c.span(()),
        "add `origin: {lat, lon, alt}` (WGS84 degrees, metres above mean sea level), or give "
        "the towers by `lat`, `lon` and `ground`: the origin is then the first tower",
    )
    return None


def first_tower(
    c: Checker, line: dict[str, Any] | None, csv: Sequence[CsvTower]
) -> tuple[float, float, float] | None:
    """(lat, lon, ground) of the first tower when it is surveyed."""
    if csv:
        return csv[0].lat, csv[0].lon, csv[0].ground
    towers = (line or {}).get("towers") or []
    if towers and is_geographic(towers[0]) and all(k in towers[0] for k in (*GEO_KEYS, "ground")):
        t = towers[0]
        g = c.q(t["ground"], Dim.LENGTH, ("powerline", "towers", 0, "ground"))
        return float(t["lat"]), float(t["lon"]), g
    return None


def local(origin: Origin, lat: float, lon: float, alt: float) -> Vec3:
    """A WGS84 point (degrees, m above mean sea level) in the local frame."""
    p = geodesy.to_local(
        (origin.lat, origin.lon, origin.alt), np.array([lat]), np.array([lon]), np.array([alt])
    )[0]
    return (round(float(p[0]), 6) + 0.0, round(float(p[1]), 6) + 0.0, round(float(p[2]), 6) + 0.0)


def near_origin(c: Checker, origin: Origin, p: Vec3, span: Span, what: str) -> bool:
    """MC234 when a surveyed point lies farther than `MAX_DISTANCE` from the origin."""
    dist = math.hypot(p[0], p[1])
    if dist <= MAX_DISTANCE:
        return True
    c.sink.error(
        "MC234",
        f"{what} is {dist / 1000:.1f} km from the origin, farther than {MAX_DISTANCE / 1000:g} km",
        span,
        "check that latitude and longitude are not swapped, and that `origin` is near the "
        "line; a longer line is several missions",
    )
    return False


def _required(c: Checker, d: dict[str, Any], path: Path, keys: Sequence[str], what: str) -> bool:
    missing = [k for k in keys if k not in d]
    for k in missing:
        c.sink.error(
            "MC102",
            f"missing field `{k}` in {what}",
            c.span(path),
            f"{what} by latitude and longitude needs " + ", ".join(f"`{x}`" for x in keys),
        )
    return not missing


def _mixed(c: Checker, d: dict[str, Any], path: Path, metric: Sequence[str], what: str) -> bool:
    both = [k for k in metric if k in d]
    if both:
        c.sink.error(
            "MC102",
            f"{what} has both `lat`/`lon` and `{both[0]}`",
            c.span((*path, both[0])),
            "give either metres from the origin or latitude and longitude, not both",
        )
    return bool(both)


def tower_base(c: Checker, t: dict[str, Any], path: Path, origin: Origin) -> Vec3 | None:
    """The base of a tower given by `lat`, `lon` and `ground`, in the local frame."""
    what = f"tower `{t['name']}`"
    if _mixed(c, t, path, ("position",), what) or not _required(
        c, t, path, ("lat", "lon", "ground"), what
    ):
        return None
    ground = c.q(t["ground"], Dim.LENGTH, (*path, "ground"))
    p = local(origin, float(t["lat"]), float(t["lon"]), ground)
    return p if near_origin(c, origin, p, c.span(path), what) else None


def csv_tower_base(c: Checker, t: CsvTower, origin: Origin) -> Vec3 | None:
    """The base of a tower of the tower CSV, in the local frame."""
    p = local(origin, t.lat, t.lon, t.ground)
    return p if near_origin(c, origin, p, t.cells["lat"], f"tower `{t.name}`") else None


def station_box(c: Checker, d: dict[str, Any], path: Path, origin: Origin) -> Box | None:
    """The box of a station given by `lat`, `lon`, `ground` and `size`: centred there,
    standing on its ground."""
    what = f"station `{d['name']}`"
    if _mixed(c, d, path, ("min", "max"), what) or not _required(
        c, d, path, ("lat", "lon", "ground", "size"), what
    ):
        return None
    ground = c.q(d["ground"], Dim.LENGTH, (*path, "ground"))
    size = [c.q(v, Dim.LENGTH, (*path, "size", i)) for i, v in enumerate(d["size"])]
    if min(size) <= 0:
        c.sink.error(
            "MC203",
            f"{what} needs a positive size",
            c.span((*path, "size")),
            "sizes are metres [east, north, up], greater than 0",
        )
        return None
    e, n, u = local(origin, float(d["lat"]), float(d["lon"]), ground)
    if not near_origin(c, origin, (e, n, u), c.span(path), what):
        return None
    return Box(
        (e - size[0] / 2, n - size[1] / 2, u), (e + size[0] / 2, n + size[1] / 2, u + size[2])
    )


def pad_position(d: dict[str, Any], origin: Origin, station: Box) -> Vec3:
    """A pad given by `lat`, `lon`: there, at the height of the station's centre."""
    e, n, _u = local(origin, float(d["lat"]), float(d["lon"]), origin.alt)
    return (e, n, station.center[2])


def degrees_in_metres(
    c: Checker, values: Sequence[float], origin: Origin | None, path: Path, what: str
) -> bool:
    """MC230 when the east and north of a metre field are the origin's latitude and
    longitude (or longitude and latitude) to within `DEGREE_MATCH` degrees, fractions both:
    degrees pasted where metres belong."""
    if origin is None or len(values) < 2:
        return False
    a, b = float(values[0]), float(values[1])
    if a == round(a) or b == round(b):
        return False
    lat, lon = origin.lat, origin.lon
    close = (abs(a - lat) <= DEGREE_MATCH and abs(b - lon) <= DEGREE_MATCH) or (
        abs(a - lon) <= DEGREE_MATCH and abs(b - lat) <= DEGREE_MATCH
    )
    if close:
        c.sink.error(
            "MC230",
            f"{what} [{a:g}, {b:g}] looks like a latitude and longitude, in a field of metres "
            "east and north of the origin",
            c.span(path),
            "give it as `lat:`, `lon:` (WGS84 degrees) and `ground:` (m above mean sea level) "
            "instead, or convert it to metres from `origin`",
        )
    return close


def auto_workspace(
    c: Checker,
    d: dict[str, Any],
    footprints: Sequence[tuple[Vec3, tuple[float, float]]],
    boxes: Sequence[Box],
) -> Box:
    """`workspace: {margin, height}`: the horizontal bounding box of the towers (a base and
    a footprint, whichever way the line runs) and of the region boxes, `margin` wider on
    every side, from the lowest of their floors to `height` above it."""
    margin = c.q(d["margin"], Dim.LENGTH, ("workspace", "margin"))
    height = c.q(d["height"], Dim.LENGTH, ("workspace", "height"))
    if margin < 0 or height <= 0:
        c.sink.error(
            "MC203",
            "the workspace needs a margin of 0 or more and a positive height",
            c.span(("workspace",)),
            "e.g. `workspace: {margin: 30 m, height: 80 m}`",
        )
    pts: list[tuple[float, float, float]] = []
    for base, (along, across) in footprints:
        r = math.hypot(along, across) / 2
        pts += [(base[0] - r, base[1] - r, base[2]), (base[0] + r, base[1] + r, base[2])]
    for b in boxes:
        pts += [b.lo, b.hi]
    if not pts:
        if c.sink.has_errors:  # the towers and stations failed: said already
            return Box((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        c.sink.error(
            "MC102",
            "a workspace by `margin` and `height` needs towers or stations to surround",
            c.span(("workspace",)),
            "give `min` and `max` instead",
        )
        return Box((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(2)]
    floor = min(min(b.lo[2] for b in boxes) if boxes else math.inf, lo[2])
    m = max(margin, 0.0)
    return Box(
        (round(lo[0] - m, 6), round(lo[1] - m, 6), round(floor, 6)),
        (round(hi[0] + m, 6), round(hi[1] + m, 6), round(floor + max(height, 0.0), 6)),
    )
