"""Waypoint reduction and the path the autopilot will actually fly.

Input: a drone's dense samples (times [K], positions [K, 3]) and one `Sortie` of the plan.
Output: a `SortiePath`: the kept waypoints (take-off climb, cruise waypoints, holds at the
targets, the point above the landing spot, landing), each with the time the autopilot
reaches it and a hold time.

The autopilot model: it climbs vertically from the pad to the take-off altitude at the
firmware's take-off speed and waits there for the planned departure; it flies straight legs
at constant speed between consecutive waypoints and waits `hold` seconds at a waypoint; a
leg slower than `MIN_LEG_SPEED` is flown at that speed after a wait at its start. The
waypoints follow the trajectory to above the landing spot and down to `LAND_FLARE` over it;
NAV_LAND descends the rest at the firmware's landing speed, so the path may land a little
later than planned.

The cruise is cut into segments between timed anchors (the climb top, every target hold, the
point above the landing spot), where the path is when the plan says. Within a segment the
waypoints are what a Douglas–Peucker split in space keeps, so that every sample of the
trajectory lies within its `Room.space` of the straight legs, and the segment is flown at
one speed that reaches its end on time: a pilot sees a speed change only where the speed
changes. Where that one-speed schedule would stray from the trajectory at the same time by
more than `Room.schedule`, the segment is cut there into two (a timed waypoint, and a speed
change). The room is the emitter's to choose (`missionc.emit.autopilot.path_room`).
"""

from __future__ import annotations

import enum
import itertools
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


def _chord_distances(pos: FloatArray, pa: FloatArray, pb: FloatArray) -> FloatArray:
    """Distance of each point [M, 3] from the segment pa → pb."""
    d = pb - pa
    dd = float(d @ d)
    if dd <= 0.0:
        out: FloatArray = np.linalg.norm(pos - pa[None, :], axis=1)
        return out
    s = np.clip(((pos - pa[None, :]) @ d) / dd, 0.0, 1.0)
    dist: FloatArray = np.linalg.norm(pos - (pa[None, :] + s[:, None] * d[None, :]), axis=1)
    return dist


@dataclass(frozen=True, slots=True)
class Room:
    """How far, per sample of the drone's trajectory [K], its autopilot path may stray: in
    space from the straight legs (`space`), and at equal times from the schedule
    (`schedule`)."""

    space: FloatArray
    schedule: FloatArray

    @staticmethod
    def uniform(n: int, tol: float) -> Room:
        return Room(np.full(n, tol), np.full(n, tol))


def _spatial_split(
    pos: FloatArray, a: int, pa: FloatArray, b: int, pb: FloatArray, room: FloatArray
) -> list[tuple[int, FloatArray]]:
    """Douglas–Peucker in space between samples a and b (kept end points pa, pb): the
    samples kept so that every sample k between lies within `room[k]` of the straight legs
    (each split at the sample that breaks its room the most)."""
    kept: list[tuple[int, FloatArray]] = []
    stack = [(a, pa, b, pb)]
    while stack:
        i, pi, j, pj = stack.pop()
        if j - i < 2:
            continue
        over = _chord_distances(pos[i + 1 : j], pi, pj) - room[i + 1 : j]
        k = int(np.argmax(over))
        if over[k] <= 0.0:
            continue
        k += i + 1
        kept.append((k, pos[k]))
        stack.append((i, pi, k, pos[k]))
        stack.append((k, pos[k], j, pj))
    kept.sort(key=lambda kp: kp[0])
    return kept


@dataclass(frozen=True, slots=True)
class _Anchor:
    """A timed end of a segment: sample index, position, and when the path is there (for
    the segment's start: when it leaves)."""

    index: int
    position: FloatArray
    time: float


def _uniform_times(
    start: _Anchor, points: list[FloatArray], end: _Anchor
) -> tuple[float, list[float]]:
    """When the path leaves `start`, and its arrival times at `points`, flying start →
    points → end at one constant speed that arrives at `end` on time (at `MIN_LEG_SPEED`,
    after a wait at the start, when that speed would be slower)."""
    chain = [start.position, *points, end.position]
    lengths = [float(np.linalg.norm(q - p)) for p, q in itertools.pairwise(chain)]
    total = sum(lengths)
    span = end.time - start.time
    if total <= 0.0 or span <= 0.0:
        return start.time, [start.time] * len(points)
    speed = max(total / span, MIN_LEG_SPEED)
    depart = end.time - total / speed
    t = depart
    out: list[float] = []
    for length in lengths[:-1]:
        t += length / speed
        out.append(t)
    return depart, out


def _lag(
    t: FloatArray,
    pos: FloatArray,
    start: _Anchor,
    depart: float,
    nodes: list[tuple[float, FloatArray]],
    end: _Anchor,
    room: FloatArray,
) -> tuple[float, int]:
    """By how much, at most, the distance at equal times between the trajectory and the
    path that leaves `start` at `depart` through `nodes` (time, position) to `end` exceeds
    `room`, and at which sample."""
    i, j = start.index, end.index
    if j - i < 2:
        return 0.0, i
    tp = np.asarray([start.time, depart] + [n[0] for n in nodes] + [end.time])
    pp = np.asarray([start.position, start.position] + [n[1] for n in nodes] + [end.position])
    keep = np.concatenate((np.diff(tp) > 1e-12, [True]))
    tp, pp = tp[keep], pp[keep]
    ts = t[i + 1 : j]
    model = np.column_stack([np.interp(ts, tp, pp[:, a]) for a in range(3)])
    err = np.linalg.norm(model - pos[i + 1 : j], axis=1) - room[i + 1 : j]
    k = int(np.argmax(err))
    return float(err[k]), i + 1 + k


def _segment(
    t: FloatArray, pos: FloatArray, start: _Anchor, end: _Anchor, room: Room
) -> list[tuple[float, FloatArray]]:
    """The cruise waypoints (time, position) from `start` to `end`: the fewest points that
    keep every sample within its room of the straight legs, flown at one speed, and a timed
    waypoint (a change of speed) wherever that schedule would stray from where the
    trajectory is at the same time by more than its room."""
    kept = _spatial_split(pos, start.index, start.position, end.index, end.position, room.space)
    points = [p for _k, p in kept]
    depart, times = _uniform_times(start, points, end)
    nodes = list(zip(times, points, strict=True))
    over, k = _lag(t, pos, start, depart, nodes, end, room.schedule)
    if over <= 0.0 or end.index - start.index < 2:
        return nodes
    mid = _Anchor(k, pos[k], float(t[k]))
    return [
        *_segment(t, pos, start, mid, room),
        (mid.time, mid.position),
        *_segment(t, pos, mid, end, room),
    ]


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
    room: Room | None = None,
) -> SortiePath:
    """The kept waypoints of one sortie (see the module docstring for the model).

    `times`, `positions`: the drone's dense samples over the whole horizon at `sample_period`;
    `profile`: the firmware's lowest take-off (it climbs at least that high), its vertical
    speed during take-off and its landing descent (fast speed, landing speed, height above
    the ground below which it lands at landing speed). The path lands when that descent
    ends, which may differ from the planned landing. `max_speed`: the fastest the drone may
    fly to catch up after a slow take-off. `tol`: the path tolerance (the take-off climb
    and the landing approach follow the trajectory within it); `room`: how far the cruise
    may stray from the trajectory at each sample, in space and in time (`tol` everywhere
    when absent; see the module docstring)."""
    pos = np.asarray(positions, dtype=np.float64)
    room = room if room is not None else Room.uniform(pos.shape[0], tol)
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
    # The cruise runs from anchor to anchor (the climb top when the drone leaves it, each
    # hold, the point above the landing spot), each segment flown at one speed.
    cur = _Anchor(c, climb, t_top + wait)
    for hs, he, visit in holds:
        # The autopilot hovers still; the trajectory may drift inside the target box during
        # the hold. Hovering midway between where it starts and ends halves the offset at
        # both ends (a point of the box: the box is convex).
        spot = 0.5 * (pos[hs] + pos[he])
        arrive = _Anchor(hs, spot, float(times[hs]))
        for tk, p in _segment(times, pos, cur, arrive, room):
            nodes.append(PathNode(tk, _vec(p), NodeKind.WAYPOINT))
        nodes.append(
            PathNode(
                float(times[hs]),
                _vec(spot),
                NodeKind.HOLD,
                hold=float(times[he] - times[hs]),
                target=visit.target,
            )
        )
        cur = _Anchor(he, spot, float(times[he]))
    if j <= after:  # no room for a level approach: land straight from the last point
        nodes.append(PathNode(float(times[i_land]), _vec(land), NodeKind.LAND))
        return _finish(sortie, nodes, max_speed)
    for tk, p in _segment(times, pos, cur, _Anchor(j, preland, float(times[j])), room):
        nodes.append(PathNode(tk, _vec(p), NodeKind.WAYPOINT))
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


def _window_mask(
    path: SortiePath, times: FloatArray, window: tuple[float, float]
) -> NDArray[np.bool_]:
    """The samples in `window`, outside the target holds (where the autopilot hovers at one
    point of the box while the trajectory may move inside it)."""
    t0, t1 = window
    mask = (times >= t0 - 1e-9) & (times <= t1 + 1e-9)
    for n in path.nodes:
        if n.kind is NodeKind.HOLD:
            mask &= ~((times > n.time + 1e-9) & (times < n.depart - 1e-9))
    out: NDArray[np.bool_] = mask
    return out


def deviation(
    path: SortiePath, times: FloatArray, positions: FloatArray, window: tuple[float, float]
) -> tuple[float, float]:
    """Largest distance between the model and the trajectory at equal times over `window`
    (outside the target holds), and its time."""
    mask = _window_mask(path, times, window)
    if not mask.any():
        return 0.0, window[0]
    err = np.linalg.norm(path_positions(path, times[mask]) - positions[mask], axis=1)
    k = int(np.argmax(err))
    return float(err[k]), float(times[mask][k])


def path_distance(
    path: SortiePath,
    times: FloatArray,
    positions: FloatArray,
    window: tuple[float, float],
    room: FloatArray | None = None,
) -> tuple[float, float, float]:
    """The distance in space between the trajectory over `window` (outside the target
    holds) and the path's straight legs, whenever they are flown, where it exceeds `room`
    (per sample) the most: (distance, its time, by how much it exceeds the room there);
    without `room`, the largest distance (and 0.0)."""
    mask = _window_mask(path, times, window)
    if not mask.any():
        return 0.0, window[0], -np.inf
    pts = positions[mask]
    corners = np.asarray([n.position for n in path.nodes], dtype=np.float64)
    best = np.full(pts.shape[0], np.inf)
    for pa, pb in itertools.pairwise(corners):
        best = np.minimum(best, _chord_distances(pts, pa, pb))
    over = best - room[mask] if room is not None else best
    k = int(np.argmax(over))
    return float(best[k]), float(times[mask][k]), float(over[k]) if room is not None else 0.0
