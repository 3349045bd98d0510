"""The run sheet: what the crew on site needs, per drone and sortie (`runsheet.md`,
`runsheet.csv`).

Input: the Mission, the Plan and the built sorties. Output: the bytes of both files: for
every sortie in take-off order, the drone, the station and pad (WGS84), when to start its
mission, when it takes off and lands (the autopilot's landing, as modelled) on the mission
clock and, with `timing.start`, in local time, the files to upload and the diverters it
installs; above the table in `runsheet.md`, the geofence's ceiling (the `.plan` format has
no fence altitude: it is a firmware parameter) and the rally points.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping
from dataclasses import dataclass

from missionc.canonical import fmt_e7, fmt_fixed
from missionc.emit.autopilot import SortieBuild
from missionc.emit.fence import fence, rally_points
from missionc.emit.manifest import sortie_paths
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan, Sortie
from missionc.vehicle.clock import wall_time

FENCE_PARAMETER = {"ardupilot": "FENCE_ALT_MAX", "px4": "GF_MAX_VER_DIST"}
"""The firmware parameter of a fence's ceiling above home."""


@dataclass(frozen=True, slots=True)
class _Row:
    sortie: Sortie
    build: SortieBuild

    @property
    def key(self) -> tuple[float, str, int]:
        return (self.sortie.takeoff, self.sortie.drone, self.sortie.index)


def _rows(plan: Plan, builds: Mapping[tuple[str, int], SortieBuild]) -> list[_Row]:
    rows = [
        _Row(s, builds[(s.drone, s.index)])
        for dp in plan.drones
        for s in dp.sorties
        if (s.drone, s.index) in builds
    ]
    return sorted(rows, key=lambda r: r.key)


def _clock(mission: Mission, t: float, *, full: bool = False) -> str:
    """`hh:mm:ss (t = 12 s)`, or `t = 12 s` without a start time (full ISO with `full`)."""
    wall = wall_time(mission.timing, t)
    at = f"t = {round(t, 1):g} s"
    if wall is None:
        return "" if full else at
    if full:
        return wall.isoformat(timespec="seconds")
    return f"{wall:%H:%M:%S} ({at})"


def _pad(r: _Row) -> str:
    sm = r.build.mission
    return f"{fmt_e7(sm.home_lat_e7)}, {fmt_e7(sm.home_lon_e7)}"


def _header(mission: Mission) -> list[str]:
    start = mission.timing.start
    when = (
        f"t = 0 is {wall_time(mission.timing, 0.0):%Y-%m-%d %H:%M:%S %z} (`timing.start`)"
        if start
        else "no `timing.start`: times are seconds on the mission clock from t = 0"
    )
    f = fence(mission)
    fw = mission.export.firmware.value
    lines = [
        f"# Run sheet: {mission.name}",
        "",
        f"- Clock: {when}.",
        f"- Firmware: {fw}; altitudes "
        + (
            "relative to each sortie's pad (its home)."
            if mission.export.altitude_mode.value == "relative"
            else "above mean sea level."
        ),
        f"- Geofence: the workspace, an inclusion polygon in every `.plan`; its ceiling is "
        f"{fmt_fixed(f.ceiling_amsl, 1)} m above mean sea level: set `{FENCE_PARAMETER[fw]}` "
        "to the height above home each drone's table row gives.",
    ]
    rally = ", ".join(
        f"{r.station} ({fmt_e7(r.lat_e7)}, {fmt_e7(r.lon_e7)}, {fmt_fixed(r.alt_amsl, 1)} m AMSL)"
        for r in rally_points(mission)
    )
    lines.append(f"- Rally points (in every `.plan`): {rally}.")
    return lines


def write_runsheet_md(
    mission: Mission, plan: Plan, builds: Mapping[tuple[str, int], SortieBuild]
) -> bytes:
    """The bytes of `runsheet.md`."""
    ceiling = fence(mission).ceiling_amsl
    lines = [
        *_header(mission),
        "",
        "## Sorties in take-off order",
        "",
        "| take-off | landing | drone | sortie | station, pad (lat, lon) | start the mission "
        "| upload | fence ceiling above home | diverters |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in _rows(plan, builds):
        s, sm = r.sortie, r.build.mission
        plan_file, wpl_file = sortie_paths(s.drone, s.index)
        lines.append(
            f"| {_clock(mission, sm.flown.takeoff)} | {_clock(mission, sm.flown.land)} at "
            f"{s.end_station} | {s.drone} | {s.index} | {s.start_station}, {_pad(r)} | "
            f"{_clock(mission, sm.start_time)} | `{plan_file}` or `{wpl_file}` "
            f"({len(sm.items)} items) | {fmt_fixed(ceiling - sm.home_alt_amsl, 1)} m | "
            f"{len(s.targets)}: {', '.join(s.targets)} |"
        )
    lines += [
        "",
        "A sortie's mission waits (NAV_DELAY) from its start until its take-off time; the "
        "landing is the autopilot's, as the build models it.",
    ]
    return ("\n".join(lines) + "\n").encode("utf-8")


CSV_COLUMNS = (
    "drone",
    "sortie",
    "station",
    "end_station",
    "pad_lat",
    "pad_lon",
    "pad_alt_amsl",
    "mission_start_s",
    "takeoff_s",
    "land_s",
    "mission_start_time",
    "takeoff_time",
    "land_time",
    "plan_file",
    "waypoints_file",
    "items",
    "fence_ceiling_above_home",
    "diverters",
)


def write_runsheet_csv(
    mission: Mission, plan: Plan, builds: Mapping[tuple[str, int], SortieBuild]
) -> bytes:
    """The bytes of `runsheet.csv`: one row per sortie, in take-off order (times in seconds
    on the mission clock, and ISO 8601 local times when the mission has a start)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    ceiling = fence(mission).ceiling_amsl
    for r in _rows(plan, builds):
        s, sm = r.sortie, r.build.mission
        plan_file, wpl_file = sortie_paths(s.drone, s.index)
        w.writerow(
            (
                s.drone,
                s.index,
                s.start_station,
                s.end_station,
                fmt_e7(sm.home_lat_e7),
                fmt_e7(sm.home_lon_e7),
                fmt_fixed(sm.home_alt_amsl, 3),
                fmt_fixed(sm.start_time, 2),
                fmt_fixed(sm.flown.takeoff, 2),
                fmt_fixed(sm.flown.land, 2),
                _clock(mission, sm.start_time, full=True),
                _clock(mission, sm.flown.takeoff, full=True),
                _clock(mission, sm.flown.land, full=True),
                plan_file,
                wpl_file,
                len(sm.items),
                fmt_fixed(ceiling - sm.home_alt_amsl, 1),
                " ".join(s.targets),
            )
        )
    return buf.getvalue().encode("utf-8")
