"""`map.kml`: the map of the build for Google Earth (KML 2.2).

Input: the `MapFeature`s of `missionc.emit.map_features` and the mission's name. Output: the
bytes of one KML document: a folder for the line (workspace, obstacles, towers, wires,
stations) and one folder per drone (its sorties' autopilot paths and the targets it
installs), positions at their altitude above mean sea level (`absolute`), a sortie's
`TimeSpan` when the mission has a start time (Google Earth's time slider). Written as text
with the standard library's XML escaping: the same build gives the same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.sax.saxutils import escape

from missionc.canonical import fmt_e7, fmt_fixed
from missionc.emit.map_features import Coord, MapFeature, Value

NS = "http://www.opengis.net/kml/2.2"
STYLES = {
    "workspace": ("ff888888", "00ffffff", 1.5),
    "obstacle": ("ff3333cc", "553333cc", 1.5),
    "tower": ("ff555555", "00ffffff", 2.0),
    "wire": ("ff111111", "00ffffff", 2.0),
    "conductor": ("ff1a1ab3", "00ffffff", 2.0),
    "station": ("ffe08030", "55e08030", 2.0),
    "target": ("ff33cc33", "00ffffff", 1.0),
    "autopilot_path": ("ff00ccff", "00ffffff", 3.0),
}
"""Line colour, fill colour (aabbggrr) and line width per kind."""


def _coord(c: Coord) -> str:
    return f"{fmt_e7(c[1])},{fmt_e7(c[0])},{fmt_fixed(c[2], 3)}"


def _value(v: Value) -> str:
    if isinstance(v, list):
        return ", ".join(v)
    if isinstance(v, bool) or v is None:
        return str(v).lower()
    return str(v)


def _geometry(f: MapFeature) -> str:
    coords = " ".join(_coord(c) for c in f.coords)
    mode = "<altitudeMode>absolute</altitudeMode>"
    if f.geometry == "Point":
        return f"<Point>{mode}<coordinates>{coords}</coordinates></Point>"
    if f.geometry == "LineString":
        return f"<LineString>{mode}<coordinates>{coords}</coordinates></LineString>"
    return (
        f"<Polygon>{mode}<outerBoundaryIs><LinearRing><coordinates>{coords}</coordinates>"
        "</LinearRing></outerBoundaryIs></Polygon>"
    )


def _placemark(f: MapFeature) -> str:
    props = dict(f.properties)
    data = "".join(
        f'<Data name="{escape(k)}"><value>{escape(_value(v))}</value></Data>'
        for k, v in (("kind", f.kind), *f.properties)
    )
    span = ""
    begin, end = props.get("takeoff_time"), props.get("land_time")
    if isinstance(begin, str) and isinstance(end, str):
        span = f"<TimeSpan><begin>{begin}</begin><end>{end}</end></TimeSpan>"
    return (
        f"<Placemark><name>{escape(f.name)}</name>{span}<styleUrl>#{f.kind}</styleUrl>"
        f"<ExtendedData>{data}</ExtendedData>{_geometry(f)}</Placemark>"
    )


def _style(kind: str) -> str:
    line, fill, width = STYLES[kind]
    return (
        f'<Style id="{kind}"><LineStyle><color>{line}</color><width>{width:g}</width>'
        f"</LineStyle><PolyStyle><color>{fill}</color></PolyStyle></Style>"
    )


def _folder(name: str, features: Sequence[MapFeature]) -> str:
    body = "\n".join(_placemark(f) for f in features)
    return f"<Folder><name>{escape(name)}</name>\n{body}\n</Folder>"


def write_kml(features: Sequence[MapFeature], mission: str) -> bytes:
    """The bytes of `map.kml`."""
    line = [f for f in features if f.drone is None]
    drones = sorted({f.drone for f in features if f.drone is not None})
    folders = [_folder("line and stations", line)] + [
        _folder(d, [f for f in features if f.drone == d]) for d in drones
    ]
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<kml xmlns="{NS}"><Document><name>{escape(mission)}</name>',
        *(_style(k) for k in STYLES),
        *folders,
        "</Document></kml>",
    ]
    return ("\n".join(parts) + "\n").encode("utf-8")
