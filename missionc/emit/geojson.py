"""`map.geojson`: the map of the build for QGIS and any GeoJSON viewer (RFC 7946).

Input: the `MapFeature`s of `missionc.emit.map_features`. Output: canonical JSON bytes of one
FeatureCollection: positions [longitude, latitude, altitude above mean sea level] (WGS84, 1e-7
degree, millimetres), polygons as closed counter-clockwise rings, every feature with its
`kind` and `name` and its properties (a sortie's path: drone, sortie, take-off and landing
times, stations, targets, items, files). Deterministic: the same build gives the same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence

from missionc.canonical import canonical_json, e7_decimal
from missionc.emit.map_features import Coord, MapFeature


def _position(c: Coord) -> list[object]:
    return [e7_decimal(c[1]), e7_decimal(c[0]), c[2]]


def _geometry(f: MapFeature) -> dict[str, object]:
    if f.geometry == "Point":
        return {"type": "Point", "coordinates": _position(f.coords[0])}
    if f.geometry == "LineString":
        return {"type": "LineString", "coordinates": [_position(c) for c in f.coords]}
    return {"type": "Polygon", "coordinates": [[_position(c) for c in f.coords]]}


def geojson_document(features: Sequence[MapFeature], mission: str) -> dict[str, object]:
    """The FeatureCollection as a JSON-ready dict."""
    return {
        "type": "FeatureCollection",
        "name": mission,
        "features": [
            {
                "type": "Feature",
                "id": f"{f.kind}/{f.name}",
                "geometry": _geometry(f),
                "properties": {"kind": f.kind, "name": f.name, **dict(f.properties)},
            }
            for f in features
        ],
    }


def write_geojson(features: Sequence[MapFeature], mission: str) -> bytes:
    """The bytes of `map.geojson`."""
    return canonical_json(geojson_document(features, mission), indent=1)
