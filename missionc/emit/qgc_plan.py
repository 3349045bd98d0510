"""QGroundControl `.plan` files (JSON).

Input: a `SortieMission`, the Mission and the firmware profile. Output: canonical JSON bytes:
`{fileType: "Plan", version: 1, groundStation: "missionc", mission: {version: 2,
firmwareType, vehicleType: 2, cruiseSpeed, hoverSpeed, plannedHomePosition, items},
geoFence: {version: 2, polygons: [{version: 1, inclusion: true, polygon}], circles: []},
rallyPoints: {version: 2, points}}`. Items are `SimpleItem`s; positioned items carry
`Altitude`, `AltitudeMode` (1 relative to home, 2 AMSL) and `AMSLAltAboveTerrain: null` as
QGroundControl writes them. The home position is `plannedHomePosition`, never an item.

The geofence is the workspace's footprint as one inclusion polygon ([lat, lon] vertices);
the plan format has no fence altitude, so its ceiling is a firmware parameter the run sheet
gives (`FENCE_ALT_MAX`, `GF_MAX_VER_DIST`). The rally points are the stations
(`missionc.emit.fence`), [lat, lon, altitude above home] as QGroundControl stores them.
"""

from __future__ import annotations

from missionc.canonical import canonical_json, e7_decimal
from missionc.emit.fence import fence, rally_points
from missionc.emit.items import MissionItem
from missionc.emit.sortie_items import SortieMission
from missionc.ir.mission import Mission
from missionc.vehicle.firmware import FirmwareProfile
from missionc.vehicle.mavlink import Frame

VEHICLE_TYPE_QUADROTOR = 2
ALTITUDE_MODE = {int(Frame.GLOBAL_RELATIVE_ALT): 1, int(Frame.GLOBAL): 2}


def _item(seq: int, item: MissionItem) -> dict[str, object]:
    out: dict[str, object] = {
        "autoContinue": item.autocontinue,
        "command": item.command,
        "doJumpId": seq,
        "frame": item.frame,
        "type": "SimpleItem",
    }
    if item.has_position:
        out["params"] = [*item.params, e7_decimal(item.lat_e7), e7_decimal(item.lon_e7), item.alt]
        out["AMSLAltAboveTerrain"] = None
        out["Altitude"] = item.alt
        out["AltitudeMode"] = ALTITUDE_MODE.get(item.frame, 1)
    else:
        out["params"] = [*item.params, 0.0, 0.0, 0.0]
    return out


def geofence_section(mission: Mission) -> dict[str, object]:
    """`geoFence`: the workspace's footprint as an inclusion polygon."""
    polygon = [[e7_decimal(lat), e7_decimal(lon)] for lat, lon in fence(mission).vertices]
    return {
        "version": 2,
        "polygons": [{"version": 1, "inclusion": True, "polygon": polygon}],
        "circles": [],
    }


def rally_section(mission: Mission, home_alt_amsl: float) -> dict[str, object]:
    """`rallyPoints`: a point above each station, its altitude relative to home."""
    points = [
        [e7_decimal(r.lat_e7), e7_decimal(r.lon_e7), round(r.alt_amsl - home_alt_amsl, 3) + 0.0]
        for r in rally_points(mission)
    ]
    return {"version": 2, "points": points}


def plan_document(
    sm: SortieMission, mission: Mission, profile: FirmwareProfile
) -> dict[str, object]:
    """The `.plan` document as a JSON-ready dict."""
    export = mission.export
    return {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "missionc",
        "mission": {
            "version": 2,
            "firmwareType": profile.qgc_firmware_type,
            "vehicleType": VEHICLE_TYPE_QUADROTOR,
            "cruiseSpeed": export.cruise_speed,
            "hoverSpeed": export.cruise_speed,
            "plannedHomePosition": [
                e7_decimal(sm.home_lat_e7),
                e7_decimal(sm.home_lon_e7),
                sm.home_alt_amsl,
            ],
            "items": [_item(i + 1, it) for i, it in enumerate(sm.items)],
        },
        "geoFence": geofence_section(mission),
        "rallyPoints": rally_section(mission, sm.home_alt_amsl),
    }


def write_plan(sm: SortieMission, mission: Mission, profile: FirmwareProfile) -> bytes:
    """The `.plan` file of one sortie (indented canonical JSON)."""
    return canonical_json(plan_document(sm, mission, profile), indent=2)
