"""Firmware profiles: what ArduPilot and PX4 accept in a mission, and the MC502 validator.

Input: a `Firmware` choice and generated `MissionItem`s. Output: a `FirmwareProfile`
(QGroundControl firmware type, whether row 0 is home, accepted (command, frame) pairs, item
limit) and the diagnostics of every item the firmware would reject. The validator runs on
the generated items before anything is written.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from missionc.diagnostics import Diagnostic
from missionc.emit.items import Cmd, Frame, MissionItem, item_summary
from missionc.ir.mission import Firmware

_POSITION_FRAMES = frozenset({Frame.GLOBAL, Frame.GLOBAL_RELATIVE_ALT})


@dataclass(frozen=True, slots=True)
class FirmwareProfile:
    """What one autopilot accepts. `accepted` maps a command to the frames allowed for it."""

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


def validate_items(
    items: Sequence[MissionItem], profile: FirmwareProfile, where: str
) -> list[Diagnostic]:
    """MC502 for every item `profile` would reject; `where` names the file ("d1 sortie 0").

    Checks: the command is accepted, in an accepted frame, parameters are finite, a
    positioned item lies on the globe, and the mission fits the firmware's item limit."""
    out: list[Diagnostic] = []
    name = profile.firmware.value
    for index, item in enumerate(items):
        frames = profile.frames_for(item.command)
        label = f"{where}, item {index} ({item.what or item_summary(item)})"
        if frames is None:
            out.append(
                Diagnostic(
                    "MC502",
                    f"{label}: {name} does not accept {item_summary(item)} in a mission",
                    item.span,
                    _hint(item, profile),
                )
            )
        elif item.frame not in frames:
            allowed = ", ".join(str(int(f)) for f in sorted(frames))
            out.append(
                Diagnostic(
                    "MC502",
                    f"{label}: {name} rejects {item_summary(item)}; frames accepted: {allowed}",
                    item.span,
                    _hint(item, profile),
                )
            )
        if (
            profile.whole_second_holds
            and item.command == Cmd.NAV_WAYPOINT
            and math.isfinite(item.params[0])
            and item.params[0] != math.floor(item.params[0])
        ):
            out.append(
                Diagnostic(
                    "MC502",
                    f"{label}: {name} keeps a waypoint hold in whole seconds; "
                    f"{item.params[0]:g} s would be cut to {math.floor(item.params[0])} s",
                    item.span,
                    "wait with NAV_DELAY (93), which takes fractional seconds",
                )
            )
        if (
            item.command == Cmd.DO_CHANGE_SPEED
            and math.isfinite(item.params[1])
            and 0.0 < item.params[1] < profile.min_speed
        ):
            out.append(
                Diagnostic(
                    "MC502",
                    f"{label}: {name} ignores speeds below {profile.min_speed:g} m/s "
                    f"(asked {item.params[1]:g} m/s)",
                    item.span,
                )
            )
        if not all(math.isfinite(p) for p in (*item.params, item.alt)):
            out.append(Diagnostic("MC502", f"{label}: a parameter is not finite", item.span))
        if item.has_position and not (
            abs(item.lat_e7) <= 900_000_000 and abs(item.lon_e7) <= 1_800_000_000
        ):
            out.append(Diagnostic("MC502", f"{label}: coordinate off the globe", item.span))
    n_rows = len(items) + (1 if profile.home_row else 0)
    if n_rows > profile.max_items:
        out.append(
            Diagnostic(
                "MC503",
                f"{where}: {n_rows} mission items exceed the {profile.max_items} that {name} "
                "can store",
                items[0].span if items else None,
                "raise export.path_tolerance or split the work into more sorties",
            )
        )
    return out


def _hint(item: MissionItem, profile: FirmwareProfile) -> str | None:
    if item.command == Cmd.DO_SET_SERVO and profile.firmware is Firmware.PX4:
        return "PX4 drives outputs with DO_SET_ACTUATOR (187)"
    if item.frame == Frame.GLOBAL_TERRAIN_ALT:
        return "use export.altitude_mode: relative or amsl"
    if item.command == Cmd.NAV_RETURN_TO_LAUNCH:
        return "PX4 takes RTL only in frame 2 (MAV_FRAME_MISSION)"
    return f"choose a command {profile.firmware.value} accepts, or another firmware"
