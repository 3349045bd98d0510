"""Waypoint reduction and the path the autopilot will actually fly.

Input: a drone's dense samples (times [K], positions [K, 3]) and one `Sortie` of the plan.
Output: a `SortiePath`: the kept waypoints (take-off climb, cruise waypoints, holds at the
targets, the point above the landing spot, landing), each with its arrival time from the
plan and a hold time.

The autopilot model: it climbs vertically from the pad to the take-off altitude at the
firmware's take-off speed and waits there for the planned departure; it flies straight legs
at constant speed between consecutive waypoints, arriving at the planned times, and waits
`hold` seconds at a waypoint; a leg slower than `MIN_LEG_SPEED` is flown at that speed after
a wait at its start. The waypoints follow the trajectory to above the landing spot and down
to `LAND_FLARE` over it; NAV_LAND descends the rest at the firmware's landing speed, so the
path may land a little later than planned. Waypoints are chosen by a Douglas–Peucker split
on the space-time curve: a leg is split at the sample farthest (at equal times) from the
model until every sample from the first leg after the climb to the landing flare is within
the tolerance.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Vec3
from missionc.ir.plan import Sortie
from missionc.vehicle.autopilot_path import LAND_FLARE, MIN_LEG_SPEED
from missionc.vehicle.clock import nearest_index
from missionc.vehicle.firmware import FirmwareProfile

FloatArray = NDArray[np.float64]


class NodeKind(enum.Enum):
    PAD = "pad"
    TAKEOFF = "takeoff"
    WAYPOINT = "waypoint"
    HOLD = "hold"
    PRELAND = "preland"
    DESCENT = "descent"  # where the landing descent slows down (model only, no item)
    LAND = "land"


@dataclass(frozen=True, slots=True)
class PathNode:
    """A point of the autopilot path: reached at `time`, left at `time + hold`."""

    time: float
    position: Vec3
    kind: NodeKind
    hold: float = 0.0
    target: str | None = None

    @property
    def depart(self) -> float:
        return self.time + self.hold


@dataclass(frozen=True, slots=True)
class SortiePath:
    """The autopilot path of one sortie; `nodes[0]` is the pad at take-off time."""

    drone: str
    sortie: int
    nodes: tuple[PathNode, ...]

    @property
    def takeoff(self) -> float:
        return self.nodes[0].time

    @property
    def land(self) -> float:
        return self.nodes[-1].time

    def leg_speeds(self) -> tuple[float, ...]:
        """Ground speed of the leg into each node after the take-off climb (nodes[2:])."""
        out = []
        for a, b in zip(self.nodes[1:], self.nodes[2:], strict=False):
            length = float(np.linalg.norm(np.subtract(b.position, a.position)))
            dt = b.time - a.depart
            out.append(length / dt if dt > 0 else 0.0)
        return tuple(out)


def _leg(t0: float, p0: FloatArray, t1: float, p1: FloatArray, t: FloatArray) -> FloatArray:
    """Positions [K, 3] at times t in [t0, t1] on one leg (constant speed, slow-leg rule)."""
    length = float(np.linalg.norm(p1 - p0))
    dt = t1 - t0
    if dt <= 0.0:
        return np.repeat(p1[None, :], t.shape[0], axis=0)
    start = t0
    if length / dt < MIN_LEG_SPEED:
        start = t1 - length / MIN_LEG_SPEED
    s = np.clip((t - start) / max(t1 - start, 1e-12), 0.0, 1.0)
    return p0[None, :] + s[:, None] * (p1 - p0)[None, :]


def _split(
    t: FloatArray, pos: FloatArray, a: int, pa: FloatArray, b: int, pb: FloatArray, tol: float
) -> list[tuple[int, FloatArray]]:
    """Douglas–Peucker on the space-time curve between samples a and b (kept end points)."""
    kept: list[tuple[int, FloatArray]] = []
    stack = [(a, pa, b, pb)]
    while stack:
        i, pi, j, pj = stack.pop()
        if j - i < 2:
            continue
        model = _leg(float(t[i]), pi, float(t[j]), pj, t[i : j + 1])
        err = np.linalg.norm(pos[i : j + 1] - model, axis=1)
        k = int(np.argmax(err[1:-1])) + 1
        if err[k] <= tol:
            continue
        k += i
        kept.append((k, pos[k]))
        stack.append((i, pi, k, pos[k]))
        stack.append((k, pos[k], j, pj))
    kept.sort(key=lambda kp: kp[0])
    return kept


def _climb_index(pos: FloatArray, i0: int, first: int, tol: float, min_climb: float) -> int:
    """The sample where the vertical take-off climb ends: the last one the trajectory stays
    within `tol` above the pad, at least `min_climb` high when the trajectory gets there,
    and before the first hold."""
    pad = pos[i0]
    horiz = np.linalg.norm(pos[i0 : first + 1, :2] - pad[None, :2], axis=1)
    off = np.nonzero(horiz > tol)[0]
    c = i0 + (int(off[0]) - 1 if off.size else first - i0)
    if pos[c, 2] - pad[2] < min_climb:
        high = np.nonzero(pos[i0 : first + 1, 2] - pad[2] >= min_climb)[0]
        c = i0 + int(high[0]) if high.size else c
    return min(max(c, i0 + 1), max(first - 1, i0 + 1))


def _preland_index(pos: FloatArray, last: int, after: int, i_land: int, tol: float) -> int:
    """The sample where the landing descent starts: level flight to above the landing spot
    (within `tol` of it), then the trajectory's descent down to `LAND_FLARE` above it."""
    land = pos[i_land]
    back = np.linalg.norm(pos[last : i_land + 1, :2] - land[None, :2], axis=1)
    off_b = np.nonzero(back > tol)[0]
    j = last + (int(off_b[-1]) + 1 if off_b.size else 0)
    j = min(max(j, after + 1), i_land - 1)
    # Waypoints follow the descent down to LAND_FLARE above the landing spot; NAV_LAND does
    # the rest at the firmware's landing speed.
    low = np.nonzero(pos[j:i_land, 2] <= land[2] + LAND_FLARE)[0]
    return j + int(low[0]) if low.size else i_land - 1


def _descent_nodes(
    t0: float, preland: FloatArray, land: FloatArray, descent: tuple[float, float, float]
) -> list[PathNode]:
    """NAV_LAND's descent from `preland` (left at t0) at the firmware's speeds: fast down to
    `slow_below` above the ground spot, then at the landing speed."""
    fast_speed, slow_speed, slow_below = descent
    drop = max(0.0, float(preland[2] - land[2]))
    fast = max(0.0, drop - slow_below)
    t = t0 + fast / fast_speed
    out: list[PathNode] = []
    if fast > 0:
        mid = (land[0], land[1], float(land[2]) + min(drop, slow_below))
        out.append(PathNode(t, (float(mid[0]), float(mid[1]), mid[2]), NodeKind.DESCENT))
    t += min(drop, slow_below) / slow_speed
    out.append(PathNode(t, _vec(land), NodeKind.LAND))
    return out


def reduce_sortie(
    times: FloatArray,
    positions: FloatArray,
    sortie: Sortie,
    tol: float,
    sample_period: float,
    profile: FirmwareProfile,
    max_speed: float = float("inf"),
) -> SortiePath:
    """The kept waypoints of one sortie (see the module docstring for the model).

    `times`, `positions`: the drone's dense samples over the whole horizon at `sample_period`;
    `profile`: the firmware's lowest take-off (it climbs at least that high), its vertical
    speed during take-off and its landing descent (fast speed, landing speed, height above
    the ground below which it lands at landing speed). The path lands when that descent
    ends, which may differ from the planned landing. `max_speed`: the fastest the drone may
    fly to catch up after a slow take-off."""
    pos = np.asarray(positions, dtype=np.float64)
    i0 = nearest_index(sortie.takeoff, sample_period)
    i_land = nearest_index(sortie.land, sample_period)
    if not 0 <= i0 < i_land < len(times):
        raise ValueError(f"sortie {sortie.drone}#{sortie.index} lies outside the trajectory")
    holds = [
        (nearest_index(v.start, sample_period), nearest_index(v.end, sample_period), v)
        for v in sortie.visits
    ]
    first = holds[0][0] if holds else i_land
    last = holds[-1][1] if holds else i0
    pad = pos[i0]
    land = pos[i_land]

    # Take-off: vertical climb while the trajectory stays above the pad.
    min_climb = profile.min_takeoff_climb
    c = _climb_index(pos, i0, first, tol, min_climb)
    climb = np.array([pad[0], pad[1], max(pos[c, 2], pad[2] + min_climb)])
    # Landing: level flight to above the landing spot, then a vertical descent.
    after = last if holds else c
    j = _preland_index(pos, last, after, i_land, tol)
    preland = np.array([land[0], land[1], pos[j, 2]])

    nodes: list[PathNode] = [PathNode(float(times[i0]), _vec(pad), NodeKind.PAD)]
    # The autopilot climbs at its own take-off speed, then waits for the planned departure.
    t_top = float(times[i0]) + float(climb[2] - pad[2]) / profile.takeoff_speed
    wait = max(0.0, float(times[c]) - t_top)
    nodes.append(PathNode(t_top, _vec(climb), NodeKind.TAKEOFF, hold=wait))
    # The first leg starts at the climb top, off the trajectory when the trajectory leaves the
    # pad sideways; the split then keeps trajectory points until the path has caught up, and
    # `_finish` drops those the drone cannot reach in time.
    cur_i, cur_p = c, climb
    for hs, he, visit in holds:
        # The autopilot hovers still; the trajectory may drift inside the target box during
        # the hold. Hovering midway between where it starts and ends halves the offset at
        # both ends (a point of the box: the box is convex).
        spot = 0.5 * (pos[hs] + pos[he])
        for k, p in _split(times, pos, cur_i, cur_p, hs, spot, tol):
            nodes.append(PathNode(float(times[k]), _vec(p), NodeKind.WAYPOINT))
        nodes.append(
            PathNode(
                float(times[hs]),
                _vec(spot),
                NodeKind.HOLD,
                hold=float(times[he] - times[hs]),
                target=visit.target,
            )
        )
        cur_i, cur_p = he, spot
    if j <= after:  # no room for a level approach: land straight from the last point
        nodes.append(PathNode(float(times[i_land]), _vec(land), NodeKind.LAND))
        return _finish(sortie, nodes, max_speed)
    for k, p in _split(times, pos, cur_i, cur_p, j, preland, tol):
        nodes.append(PathNode(float(times[k]), _vec(p), NodeKind.WAYPOINT))
    nodes.append(PathNode(float(times[j]), _vec(preland), NodeKind.PRELAND))
    nodes.extend(_descent_nodes(float(times[j]), preland, land, profile.descent))
    return _finish(sortie, nodes, max_speed)


def _finish(sortie: Sortie, nodes: list[PathNode], max_speed: float) -> SortiePath:
    """Drop the waypoints a late take-off cannot reach in time at `max_speed` (the first
    reachable one is where the path catches up with the plan), then add slow-leg waits."""
    top = nodes[1]
    k = 2
    while (
        k < len(nodes) - 1
        and nodes[k].kind is NodeKind.WAYPOINT
        and (nodes[k].time - top.depart) * max_speed
        < float(np.linalg.norm(np.subtract(nodes[k].position, top.position)))
    ):
        k += 1
    return SortiePath(sortie.drone, sortie.index, tuple(_slow_leg_holds(nodes[:2] + nodes[k:])))


def _vec(p: FloatArray) -> Vec3:
    return (float(p[0]), float(p[1]), float(p[2]))


def _slow_leg_holds(nodes: list[PathNode]) -> list[PathNode]:
    """Turn the slow-leg rule into explicit holds: wait at a leg's start, then fly."""
    out = list(nodes)
    for i in range(1, len(out) - 1):
        a, b = out[i], out[i + 1]
        length = float(np.linalg.norm(np.subtract(b.position, a.position)))
        dt = b.time - a.depart
        if dt > 0 and length / dt < MIN_LEG_SPEED:
            out[i] = replace(a, hold=a.hold + dt - length / MIN_LEG_SPEED)
    return out


def with_positions(path: SortiePath, positions: FloatArray) -> SortiePath:
    """The same path through other node positions (e.g. the transmitted, quantised ones)."""
    nodes = tuple(replace(n, position=_vec(p)) for n, p in zip(path.nodes, positions, strict=True))
    return SortiePath(path.drone, path.sortie, tuple(_slow_leg_holds(list(nodes))))


def path_positions(path: SortiePath, times: FloatArray) -> FloatArray:
    """Positions [K, 3] of the autopilot model at `times` (clamped to the sortie)."""
    t_pts: list[float] = []
    p_pts: list[Vec3] = []
    for n in path.nodes:
        t_pts.append(n.time)
        p_pts.append(n.position)
        if n.hold > 0:
            t_pts.append(n.depart)
            p_pts.append(n.position)
    tp = np.asarray(t_pts)
    pp = np.asarray(p_pts)
    # Make the breakpoints strictly increasing for interpolation (zero-time steps collapse).
    keep = np.concatenate((np.diff(tp) > 1e-12, [True]))
    tp, pp = tp[keep], pp[keep]
    t = np.asarray(times, dtype=np.float64)
    return np.column_stack([np.interp(t, tp, pp[:, a]) for a in range(3)])


def cruise_window(path: SortiePath) -> tuple[float, float]:
    """From the first waypoint after the take-off leg to the start of the landing descent: the
    part of the sortie the path tolerance governs."""
    t0 = path.nodes[2].time if len(path.nodes) > 3 else path.nodes[1].time
    t1 = next(n.time for n in path.nodes if n.kind in (NodeKind.PRELAND, NodeKind.LAND))
    return t0, max(t0, t1)


def deviation(
    path: SortiePath, times: FloatArray, positions: FloatArray, window: tuple[float, float]
) -> tuple[float, float]:
    """Largest distance between the model and the trajectory over `window` (outside the
    target holds, where the autopilot hovers at one point of the box while the trajectory
    may move inside it), and its time."""
    t0, t1 = window
    mask = (times >= t0 - 1e-9) & (times <= t1 + 1e-9)
    for n in path.nodes:
        if n.kind is NodeKind.HOLD:
            mask &= ~((times > n.time + 1e-9) & (times < n.depart - 1e-9))
    if not mask.any():
        return 0.0, t0
    err = np.linalg.norm(path_positions(path, times[mask]) - positions[mask], axis=1)
    k = int(np.argmax(err))
    return float(err[k]), float(times[mask][k])
