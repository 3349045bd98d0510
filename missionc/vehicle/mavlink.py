"""MAVLink numbers the autopilots understand: MAV_CMD commands and MAV_FRAME frames.

Input: none (constants of the MAVLink common message set). Output: `Cmd` and `Frame`, read by
the firmware profiles (what each autopilot accepts) and by emission (the items it writes).
"""

from __future__ import annotations

import enum


class Cmd(enum.IntEnum):
    """MAV_CMD values used or recognised by the emitter."""

    NAV_WAYPOINT = 16
    NAV_LOITER_TIME = 19
    NAV_RETURN_TO_LAUNCH = 20
    NAV_LAND = 21
    NAV_TAKEOFF = 22
    NAV_DELAY = 93
    NAV_PAYLOAD_PLACE = 94
    CONDITION_DELAY = 112
    DO_CHANGE_SPEED = 178
    DO_SET_SERVO = 183
    DO_SET_ACTUATOR = 187
    DO_GRIPPER = 211


class Frame(enum.IntEnum):
    """MAV_FRAME values."""

    GLOBAL = 0  # altitude above mean sea level
    MISSION = 2  # no coordinate
    GLOBAL_RELATIVE_ALT = 3  # altitude above home
    GLOBAL_TERRAIN_ALT = 10
