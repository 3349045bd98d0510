"""`QGC WPL 110` waypoint files (Mission Planner's text format).

Input: a `SortieMission`. Output: the file's bytes: a header line,
then one tab-separated row per item, `INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT
AUTOCONTINUE`, LF line endings. Row 0 is the home position (the pad) for every firmware:
QGroundControl's text loader takes row 0 of a 110 file as the planned home and the mission
from row 1, for ArduPilot and PX4 alike; an upload to PX4 leaves it out
(`sortie_items.upload_items`).
"""

from __future__ import annotations

from missionc.canonical import fmt_e7, fmt_fixed
from missionc.emit.items import MissionItem
from missionc.emit.sortie_items import SortieMission, waypoint_rows

HEADER = "QGC WPL 110"
PARAM_DECIMALS = 6
ALT_DECIMALS = 3


def _row(index: int, item: MissionItem) -> str:
    lat = fmt_e7(item.lat_e7) if item.has_position or index == 0 else "0.0000000"
    lon = fmt_e7(item.lon_e7) if item.has_position or index == 0 else "0.0000000"
    cols = [
        str(index),
        "1" if index == 0 else "0",
        str(item.frame),
        str(item.command),
        *(fmt_fixed(p, PARAM_DECIMALS) for p in item.params),
        lat,
        lon,
        fmt_fixed(item.alt, ALT_DECIMALS),
        "1" if item.autocontinue else "0",
    ]
    return "\t".join(cols)


def write_wpl(sm: SortieMission) -> bytes:
    """The `.waypoints` file of one sortie."""
    rows = [HEADER] + [_row(i, it) for i, it in enumerate(waypoint_rows(sm))]
    return ("\n".join(rows) + "\n").encode("ascii")
