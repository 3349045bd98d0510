"""Firmware profiles as data: what ArduPilot and PX4 accept in a mission and how they fly
their take-off and landing.

Input: a `Firmware` choice. Output: its `FirmwareProfile`: QGroundControl firmware type,
whether an upload's item 0 is home (every `.waypoints` file has a home row either way),
accepted (command, frame) pairs, item limit, and the vertical moves the
firmware flies by itself (minimum take-off climb, take-off speed, landing descent), which the
assignment's leg times, the trajectory's columns and emission's autopilot path all read.
"""

from __future__ import annotations

from dataclasses import dataclass

from missionc.ir.mission import Firmware
from missionc.vehicle.mavlink import Cmd, Frame

_POSITION_FRAMES = frozenset({Frame.GLOBAL, Frame.GLOBAL_RELATIVE_ALT})


@dataclass(frozen=True, slots=True)
class FirmwareProfile:
    """What one autopilot accepts. `home_row`: item 0 of a mission upload is the home
    position (ArduPilot); without it (PX4) an uploader leaves the waypoint file's home row
    out. `accepted` maps a command to the frames allowed for it."""

    firmware: Firmware
    qgc_firmware_type: int
    home_row: bool
    accepted: tuple[tuple[int, frozenset[int]], ...]
    max_items: int
    whole_second_holds: bool = False
    min_speed: float = 0.0
    min_takeoff_climb: float = 1.0
    takeoff_speed: float = 1.5
    descent: tuple[float, float, float] = (1.5, 0.5, 10.0)
    """Landing: descent speed, landing speed, and the height below which it is used."""

    def frames_for(self, command: int) -> frozenset[int] | None:
        """Frames accepted for `command`, or None when the firmware rejects the command."""
        for cmd, frames in self.accepted:
            if cmd == command:
                return frames
        return None


_ANY_FRAME = frozenset({Frame.GLOBAL, Frame.MISSION, Frame.GLOBAL_RELATIVE_ALT})
_AP_NAV = frozenset({Frame.GLOBAL, Frame.GLOBAL_RELATIVE_ALT, Frame.GLOBAL_TERRAIN_ALT})

ARDUPILOT = FirmwareProfile(
    firmware=Firmware.ARDUPILOT,
    qgc_firmware_type=3,
    home_row=True,
    accepted=(
        (Cmd.NAV_WAYPOINT, _AP_NAV),
        (Cmd.NAV_LOITER_TIME, _AP_NAV),
        (Cmd.NAV_RETURN_TO_LAUNCH, _ANY_FRAME),
        (Cmd.NAV_LAND, _AP_NAV),
        (Cmd.NAV_TAKEOFF, _AP_NAV),
        (Cmd.NAV_DELAY, _ANY_FRAME),
        (Cmd.NAV_PAYLOAD_PLACE, _AP_NAV),
        (Cmd.CONDITION_DELAY, _ANY_FRAME),
        (Cmd.DO_CHANGE_SPEED, _ANY_FRAME),
        (Cmd.DO_SET_SERVO, _ANY_FRAME),
        (Cmd.DO_GRIPPER, _ANY_FRAME),
    ),
    # A conservative limit: boards without an SD card keep missions in about 16 kB.
    max_items=700,
    # AP_Mission keeps a NAV_WAYPOINT's hold (param1) in a 16-bit integer of seconds, and
    # AC_WPNav ignores horizontal speeds below WPNAV_WP_SPEED_MIN (20 cm/s).
    whole_second_holds=True,
    min_speed=0.2,
    # Take-offs lower than about a metre are unreliable (the vehicle may disarm again).
    min_takeoff_climb=1.0,
    takeoff_speed=2.5,  # WPNAV_SPEED_UP default
    descent=(1.5, 0.5, 10.0),  # WPNAV_SPEED_DN, LAND_SPEED, LAND_ALT_LOW defaults
)

PX4 = FirmwareProfile(
    firmware=Firmware.PX4,
    qgc_firmware_type=12,
    home_row=False,
    accepted=(
        (Cmd.NAV_WAYPOINT, _POSITION_FRAMES),
        (Cmd.NAV_LOITER_TIME, _POSITION_FRAMES),
        (Cmd.NAV_RETURN_TO_LAUNCH, frozenset({Frame.MISSION})),
        (Cmd.NAV_LAND, _POSITION_FRAMES),
        (Cmd.NAV_TAKEOFF, _POSITION_FRAMES),
        (Cmd.NAV_DELAY, frozenset({Frame.MISSION})),
        (Cmd.DO_CHANGE_SPEED, frozenset({Frame.MISSION})),
        (Cmd.DO_SET_ACTUATOR, frozenset({Frame.MISSION})),
        (Cmd.DO_GRIPPER, frozenset({Frame.MISSION})),
    ),
    max_items=2000,
    # MIS_TAKEOFF_ALT (default 2.5 m) is the lowest altitude PX4 takes off to.
    min_takeoff_climb=2.5,
    takeoff_speed=1.5,  # MPC_TKO_SPEED default
    # MPC_Z_V_AUTO_DN, MPC_LAND_SPEED defaults; PX4 slows down between MPC_LAND_ALT1 (10 m)
    # and MPC_LAND_ALT2 (5 m), taken here as a step at 7.5 m.
    descent=(1.5, 0.7, 7.5),
)

PROFILES = {Firmware.ARDUPILOT: ARDUPILOT, Firmware.PX4: PX4}


def profile_for(firmware: Firmware) -> FirmwareProfile:
    return PROFILES[firmware]
