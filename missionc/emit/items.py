"""MAVLink mission items, as both file formats and the mission protocol carry them.

Input: command numbers, frames, parameters and WGS84 coordinates. Output: `MissionItem`
values that the writers (`wpl`, `qgc_plan`) and the firmware validator (`item_check`) share.
The command and frame numbers are `missionc.vehicle.mavlink`'s.
Coordinates are held as integers of 1e-7 degree, exactly what MISSION_ITEM_INT transmits,
so a file and an upload describe the same point.
"""

from __future__ import annotations

from dataclasses import dataclass

from missionc.ir.span import Span
from missionc.vehicle.mavlink import Cmd

NAV_COMMANDS = frozenset(
    {
        Cmd.NAV_WAYPOINT,
        Cmd.NAV_LOITER_TIME,
        Cmd.NAV_RETURN_TO_LAUNCH,
        Cmd.NAV_LAND,
        Cmd.NAV_TAKEOFF,
        Cmd.NAV_PAYLOAD_PLACE,
    }
)
"""Commands that carry a position (a coordinate in params 5–7)."""

SPEED_TYPE_GROUND = 1.0
"""DO_CHANGE_SPEED param1: ground speed."""
GRIPPER_RELEASE = 0.0
"""DO_GRIPPER param2: release."""


def deg_to_e7(deg: float) -> int:
    """Degrees to the integer 1e-7 degree units of MISSION_ITEM_INT."""
    return round(deg * 1e7)


@dataclass(frozen=True, slots=True)
class MissionItem:
    """One mission item. `lat_e7`/`lon_e7` are 1e-7 degree, `alt` metres in `frame`.

    `what` says in words why the item is there ("take-off at rs1", "hold at t3"), and
    `span` points at the mission-file node it came from; both are for diagnostics only."""

    command: int
    frame: int
    params: tuple[float, float, float, float]
    lat_e7: int = 0
    lon_e7: int = 0
    alt: float = 0.0
    autocontinue: bool = True
    what: str = ""
    span: Span | None = None

    @property
    def lat(self) -> float:
        return self.lat_e7 / 1e7

    @property
    def lon(self) -> float:
        return self.lon_e7 / 1e7

    @property
    def has_position(self) -> bool:
        return self.command in NAV_COMMANDS


def item_summary(item: MissionItem) -> str:
    """A short text form for messages: `NAV_WAYPOINT (16) frame 3`."""
    try:
        name = Cmd(item.command).name
    except ValueError:
        name = "MAV_CMD"
    return f"{name} ({item.command}) frame {item.frame}"
