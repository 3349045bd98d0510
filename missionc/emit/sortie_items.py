"""One sortie's autopilot path → the MAVLink mission items both file formats carry.

Input: the Mission (origin, export options, spans), the `Sortie`, its reduced `SortiePath`
and the firmware profile. Output: a `SortieMission`: home position, the items in order
(without the home row, which the writers add) and the path as the vehicle will fly
it, i.e. through the transmitted (quantised) coordinates; the rows of the waypoint file (home
first, always) and the items of an upload (home first where the firmware takes one).

Item order: [NAV_DELAY until the planned take-off], NAV_TAKEOFF above the pad, then per
waypoint [DO_CHANGE_SPEED when the leg speed changes] NAV_WAYPOINT (param1 = hold; on
ArduPilot, which keeps holds in whole seconds, a fractional hold is a NAV_DELAY after the
waypoint), with a DO_GRIPPER release after each target hold, and NAV_LAND at the landing spot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from missionc.emit.geo import to_enu, to_geodetic
from missionc.emit.items import GRIPPER_RELEASE, SPEED_TYPE_GROUND, MissionItem
from missionc.emit.waypoints import NodeKind, PathNode, SortiePath, with_positions
from missionc.ir.mission import AltitudeMode, Mission
from missionc.ir.plan import Sortie
from missionc.ir.span import Span
from missionc.vehicle.firmware import FirmwareProfile
from missionc.vehicle.mavlink import Cmd, Frame

FloatArray = NDArray[np.float64]

SPEED_DECIMALS = 2
HOLD_DECIMALS = 2
ALT_DECIMALS = 3


@dataclass(frozen=True, slots=True)
class SortieMission:
    """Everything a mission file of one sortie holds."""

    drone: str
    sortie: int
    home_lat_e7: int
    home_lon_e7: int
    home_alt_amsl: float
    items: tuple[MissionItem, ...]
    flown: SortiePath
    start_time: float
    starts: tuple[float, ...] = ()
    """Per item, the mission time the autopilot makes it current (a waypoint: when it leaves
    the one before; an action after a hold: when the hold ends)."""

    @property
    def waypoint_count(self) -> int:
        return sum(1 for it in self.items if it.command == Cmd.NAV_WAYPOINT)

    def resume_point(self, t: float) -> tuple[float, int] | None:
        """Where to pick this mission up in flight at t with a new upload: (when, index of
        the item to make current, in `items`). A hold in progress at t is finished first, so
        `when` is its end then; the release that ends a hold by `when` has been done by the
        mission flown so far, so it is never the item resumed (it would drop the next
        diverter). None when no item starts at or after `when`."""
        when = t
        for node in self.flown.nodes:
            if node.kind is NodeKind.HOLD and node.time <= t < node.depart:
                when = node.depart
        for i, (item, start) in enumerate(zip(self.items, self.starts, strict=True)):
            if start < when - 1e-9:
                continue
            if item.command == Cmd.DO_GRIPPER and start <= when + 1e-9:
                continue
            return when, i
        return None


def sortie_start(mission: Mission, sortie: Sortie, previous: Sortie | None) -> float:
    """Mission time at which the sortie's mission is started: 0 for the first sortie of a
    drone, the end of the refill before it otherwise."""
    del mission
    return previous.refill_end if previous is not None else 0.0


@dataclass
class _Items:
    """The items of one sortie as they are written, each with the mission time at which the
    autopilot makes it current, and the transmitted coordinates of the path's nodes."""

    mission: Mission
    lat_e7: NDArray[np.int64]
    lon_e7: NDArray[np.int64]
    amsl: FloatArray
    relative: bool
    drone_span: Span
    items: list[MissionItem] = field(default_factory=list)
    starts: list[float] = field(default_factory=list)

    def add(self, item: MissionItem, start: float) -> None:
        self.items.append(item)
        self.starts.append(start)

    def delay(self, seconds: float, what: str, start: float) -> None:
        self.add(_delay_item(seconds, what, self.drone_span), start)

    def alt(self, i: int) -> float:
        value = float(self.amsl[i]) - float(self.amsl[0]) if self.relative else float(self.amsl[i])
        return round(value, ALT_DECIMALS) + 0.0

    def nav(self, cmd: Cmd, i: int, p1: float, what: str, target: str | None = None) -> MissionItem:
        span = self.mission.target(target).span if target else self.drone_span
        return MissionItem(
            int(cmd),
            int(Frame.GLOBAL_RELATIVE_ALT if self.relative else Frame.GLOBAL),
            (p1, 0.0, 0.0, 0.0),
            int(self.lat_e7[i]),
            int(self.lon_e7[i]),
            self.alt(i),
            what=what,
            span=span,
        )


def _takeoff_items(w: _Items, sortie: Sortie, flown: SortiePath, start_time: float) -> None:
    """The wait for the take-off time (with `export.nav_delay`), NAV_TAKEOFF and the wait at
    the top of the climb."""
    wait = round(sortie.takeoff - start_time, HOLD_DECIMALS)
    if w.mission.export.nav_delay and wait > 0:
        w.delay(wait, f"wait for take-off at t = {sortie.takeoff:g} s", start_time)
    nodes = flown.nodes
    w.add(w.nav(Cmd.NAV_TAKEOFF, 1, 0.0, f"take-off at {sortie.start_station}"), sortie.takeoff)
    climb_wait = round(nodes[1].hold, HOLD_DECIMALS)
    if climb_wait > 0:  # NAV_TAKEOFF has no hold parameter
        w.delay(climb_wait, f"wait {climb_wait:g} s after take-off", nodes[1].time)


def _node_items(
    w: _Items, node: PathNode, i: int, leave: float, hold: float, profile: FirmwareProfile
) -> None:
    """The waypoint of node i (a hold at a target with its release, a cruise waypoint or
    the point above the landing spot), left for at `leave`, with its hold."""
    # A fractional wait on a firmware that keeps waypoint holds in whole seconds is a
    # NAV_DELAY after the waypoint instead (it takes fractional seconds).
    delay = profile.whole_second_holds and hold != math.floor(hold)
    p1 = 0.0 if delay else hold
    if node.kind is NodeKind.HOLD:
        w.add(w.nav(Cmd.NAV_WAYPOINT, i, p1, f"hold at {node.target}", node.target), leave)
        if delay:
            w.delay(hold, f"hold at {node.target}", node.time)
        w.add(
            MissionItem(
                int(Cmd.DO_GRIPPER),
                int(Frame.MISSION),
                (1.0, GRIPPER_RELEASE, 0.0, 0.0),
                what=f"release a diverter at {node.target}",
                span=w.mission.target(node.target).span if node.target else w.drone_span,
            ),
            node.depart,
        )
    else:
        what = "above the landing spot" if node.kind is NodeKind.PRELAND else "waypoint"
        w.add(w.nav(Cmd.NAV_WAYPOINT, i, p1, what), leave)
        if delay:
            w.delay(hold, f"wait {hold:g} s", node.time)


def _route_items(w: _Items, sortie: Sortie, flown: SortiePath, profile: FirmwareProfile) -> None:
    """From the climb to NAV_LAND: a speed change where the leg speed changes, each node's
    waypoint and hold."""
    nodes = flown.nodes
    speeds = flown.leg_speeds()
    speed_now: float | None = None
    for i in range(2, len(nodes)):
        node = nodes[i]
        leave = nodes[i - 1].depart  # the autopilot heads for node i from then on
        if node.kind is NodeKind.LAND:
            w.add(w.nav(Cmd.NAV_LAND, i, 0.0, f"land at {sortie.end_station}"), leave)
            break
        if node.kind is NodeKind.DESCENT:  # part of NAV_LAND's descent
            continue
        speed = round(max(speeds[i - 2], 0.0), SPEED_DECIMALS)
        if speed > 0 and speed != speed_now:
            w.add(
                MissionItem(
                    int(Cmd.DO_CHANGE_SPEED),
                    int(Frame.MISSION),
                    (SPEED_TYPE_GROUND, speed, -1.0, 0.0),
                    what=f"speed {speed:g} m/s",
                    span=w.drone_span,
                ),
                leave,
            )
            speed_now = speed
        _node_items(w, node, i, leave, round(node.hold, HOLD_DECIMALS), profile)


def build_sortie(
    mission: Mission,
    sortie: Sortie,
    path: SortiePath,
    profile: FirmwareProfile,
    start_time: float,
) -> SortieMission:
    """Mission items of one sortie and the path through the coordinates they transmit."""
    enu = np.asarray([n.position for n in path.nodes], dtype=np.float64)
    lat_e7, lon_e7, amsl = to_geodetic(mission.origin, enu)
    amsl = np.round(amsl, ALT_DECIMALS)
    flown = with_positions(path, to_enu(mission.origin, lat_e7, lon_e7, amsl))
    relative = mission.export.altitude_mode is AltitudeMode.RELATIVE
    w = _Items(mission, lat_e7, lon_e7, amsl, relative, mission.drone(sortie.drone).span)
    _takeoff_items(w, sortie, flown, start_time)
    _route_items(w, sortie, flown, profile)
    return SortieMission(
        drone=sortie.drone,
        sortie=sortie.index,
        home_lat_e7=int(lat_e7[0]),
        home_lon_e7=int(lon_e7[0]),
        home_alt_amsl=float(amsl[0]),
        items=tuple(w.items),
        flown=flown,
        start_time=start_time,
        starts=tuple(w.starts),
    )


def _delay_item(seconds: float, what: str, span: Span) -> MissionItem:
    return MissionItem(
        int(Cmd.NAV_DELAY),
        int(Frame.MISSION),
        (seconds, -1.0, -1.0, -1.0),
        what=what,
        span=span,
    )


def home_item(sm: SortieMission) -> MissionItem:
    """The home position (AMSL, at the pad): row 0 of every `QGC WPL 110` file, and item 0 of
    an upload to a firmware that takes one (ArduPilot, which overwrites it on arming)."""
    return MissionItem(
        int(Cmd.NAV_WAYPOINT),
        int(Frame.GLOBAL),
        (0.0, 0.0, 0.0, 0.0),
        sm.home_lat_e7,
        sm.home_lon_e7,
        sm.home_alt_amsl,
        what="home",
    )


def upload_items(sm: SortieMission, profile: FirmwareProfile) -> tuple[MissionItem, ...]:
    """The items an upload sends over the mission protocol: home first where the firmware
    takes a home item (`FirmwareProfile.home_row`: ArduPilot), none on PX4."""
    return ((home_item(sm),) if profile.home_row else ()) + sm.items


def waypoint_rows(sm: SortieMission) -> tuple[MissionItem, ...]:
    """The rows of the `.waypoints` file: home first for every firmware, as QGroundControl
    reads a `QGC WPL 110` file (row 0 is the planned home position) and writes one."""
    return (home_item(sm), *sm.items)
