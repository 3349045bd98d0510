"""The MC502/MC503 validator: generated mission items against a firmware's profile.

Input: the generated `MissionItem`s of an upload (home first where the firmware takes one)
and a `FirmwareProfile` (`missionc.vehicle.firmware`).
Output: the diagnostics of every item the firmware would reject. The validator runs on the
generated items before anything is written.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from missionc.diagnostics import Diagnostic
from missionc.emit.items import MissionItem, item_summary
from missionc.ir.mission import Firmware
from missionc.vehicle.firmware import FirmwareProfile
from missionc.vehicle.mavlink import Cmd, Frame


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
    n_rows = len(items)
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
