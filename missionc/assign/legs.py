"""Leg geometry and leg times of the assignment stage.

Input: points (station centres, pads, target centres, home centres) and the mission's
obstacle boxes. Output: leg lengths (metres) around the obstacles and leg times in whole
periods T, from the per-axis estimate of METHOD.md (Mueller–Hehn–D'Andrea primitives).

A leg is the straight segment when it clears every obstacle box expanded by `DETOUR_MARGIN`;
otherwise it goes over the top (`detour`): it climbs to a cruise height above every box it
would cross, flies level and descends, raising the cruise height until all three segments
clear the boxes. The climb reaches the cruise height where the ground track enters the
boxes' footprints and the descent leaves it where the track leaves them, when those slanted
pieces clear every box; else the climb and the descent are vertical.
A straight leg is timed by `rest_time` (the per-axis estimate, never below `fastest_time`,
the rest-to-rest flight the trajectory's primitives can achieve at best); a detoured leg by
`travel_time` of its `over_the_top` pieces: the estimate of its summed per-axis travel, as
one move with the axes together. The trajectory NLP blends the detour's corners, so that is
the time it flies the leg in; timing the climb, level flight and descent each from rest to
rest (a stop at every corner) only lengthened the plans and lowered ρ (docs/trajectory.md).
The trajectory's guess splits the leg's time between the pieces in proportion to their
`rest_time`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

# The clock's and the vehicle's leg-time rules, named here for the assignment's modules.
from missionc.ir.mission import Mission
from missionc.vehicle.clock import periods as periods
from missionc.vehicle.legtime import axis_time as axis_time
from missionc.vehicle.legtime import fastest_time as fastest_time
from missionc.vehicle.legtime import rest_time, travel_time

FloatArray = NDArray[np.float64]

DETOUR_MARGIN = 0.1
"""Default metres kept between a detour and the obstacle box it goes over (the boxes of
towers and wires already include their clearance)."""


def segments_hit(p: FloatArray, q: FloatArray, lo: FloatArray, hi: FloatArray) -> NDArray[np.bool_]:
    """For segments p→q (m, 3) and boxes [lo, hi] (b, 3): (m, b) True where the segment
    enters the open interior of the box (slab test)."""
    if lo.shape[0] == 0 or p.shape[0] == 0:
        return np.zeros((p.shape[0], lo.shape[0]), dtype=bool)
    d = (q - p)[:, None, :]
    p0 = p[:, None, :]
    eps = 1e-9
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo[None, :, :] - p0) / d
        t2 = (hi[None, :, :] - p0) / d
    tmin = np.minimum(t1, t2)
    tmax = np.maximum(t1, t2)
    flat = np.abs(d) < 1e-12
    inside = (p0 > lo[None, :, :] + eps) & (p0 < hi[None, :, :] - eps)
    tmin = np.where(flat, np.where(inside, -np.inf, np.inf), tmin)
    tmax = np.where(flat, np.where(inside, np.inf, -np.inf), tmax)
    enter = np.maximum(tmin.max(axis=2), 0.0)
    leave = np.minimum(tmax.min(axis=2), 1.0)
    return np.asarray(leave - enter > 1e-9, dtype=bool)


@dataclass(frozen=True, slots=True)
class Obstacles:
    """Obstacle boxes expanded by the detour margin; `top` is the ceiling of detours."""

    lo: FloatArray
    hi: FloatArray
    top: float

    @staticmethod
    def from_boxes(
        boxes: list[tuple[tuple[float, float, float], tuple[float, float, float]]],
        top: float,
        margin: float = DETOUR_MARGIN,
    ) -> Obstacles:
        lo = np.array([b[0] for b in boxes], dtype=np.float64).reshape(-1, 3) - margin
        hi = np.array([b[1] for b in boxes], dtype=np.float64).reshape(-1, 3) + margin
        return Obstacles(lo, hi, top)


def mission_obstacles(mission: Mission) -> Obstacles:
    """The mission's obstacle boxes expanded by the larger of `DETOUR_MARGIN` and ε (a leg
    over the top keeps the robustness margin), under the workspace's ceiling."""
    boxes = [(o.box.lo, o.box.hi) for o in mission.obstacles]
    margin = max(DETOUR_MARGIN, mission.safety.epsilon)
    return Obstacles.from_boxes(boxes, mission.workspace.hi[2], margin)


def _contains(obs: Obstacles, p: FloatArray) -> NDArray[np.bool_]:
    """Boxes whose closed expanded extent holds p (ignored for legs from or to p)."""
    return np.asarray(np.all((obs.lo <= p) & (p <= obs.hi), axis=1), dtype=bool)


def _footprint_span(
    p: FloatArray, q: FloatArray, lo: FloatArray, hi: FloatArray
) -> tuple[float, float]:
    """The fractions of the way p → q (3,) where its ground track first enters and last
    leaves the footprints (x, y) of the boxes [lo, hi] (b, 3) (0 and 1 when it never does)."""
    d = q[:2] - p[:2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo[:, :2] - p[:2]) / d
        t2 = (hi[:, :2] - p[:2]) / d
    flat = np.abs(d) < 1e-12
    inside = (p[:2] >= lo[:, :2]) & (p[:2] <= hi[:, :2])
    tmin = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2)).max(axis=1)
    tmax = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2)).min(axis=1)
    cross = tmax >= tmin
    if not cross.any():
        return 0.0, 1.0
    return float(np.clip(tmin[cross].min(), 0.0, 1.0)), float(np.clip(tmax[cross].max(), 0.0, 1.0))


def detour(p: FloatArray, q: FloatArray, obs: Obstacles) -> list[FloatArray]:
    """The polyline from p to q over the top of the boxes the straight segment crosses: up to
    a cruise height above them, level, down to q. The climb goes on while the drone flies
    towards the boxes and the descent starts once past them (corners at the cruise height
    where the ground track enters and leaves the boxes' footprints) when those slanted
    pieces clear every box; else the climb and the descent are vertical, over p and q."""
    keep = ~(_contains(obs, p) | _contains(obs, q))
    obs = Obstacles(obs.lo[keep], obs.hi[keep], obs.top)
    hit = segments_hit(p[None], q[None], obs.lo, obs.hi)[0]
    if not hit.any():
        return [p, q]
    over = hit.copy()
    z = max(float(obs.hi[hit, 2].max()) + 1e-6, float(p[2]), float(q[2]))
    for _ in range(len(obs.lo) + 1):
        a = np.array([p[0], p[1], z])
        b = np.array([q[0], q[1], z])
        hits = segments_hit(np.stack([p, a, b]), np.stack([a, b, q]), obs.lo, obs.hi)
        if not hits.any():
            break
        over |= hits.any(axis=0)
        z = max(z, float(obs.hi[hits.any(axis=0), 2].max()) + 1e-6)
    t_in, t_out = _footprint_span(p, q, obs.lo[over], obs.hi[over])
    ea = np.array([*(p[:2] + t_in * (q[:2] - p[:2])), z])
    eb = np.array([*(p[:2] + t_out * (q[:2] - p[:2])), z])
    if not segments_hit(np.stack([p, ea, eb]), np.stack([ea, eb, q]), obs.lo, obs.hi).any():
        a, b = ea, eb
    pts = [p]
    for r in (a, b):
        if float(np.linalg.norm(r - pts[-1])) > 1e-9:
            pts.append(r)
    pts.append(q)
    return pts


def over_the_top(p: FloatArray, q: FloatArray, corners: FloatArray) -> FloatArray:
    """The pieces of legs p → q (…, 3) flown over the top: per-axis |Δ| (…, 3 pieces, 3) of
    the climb from p, the level flight and the descent to q, with `corners` (…, 3) the cruise
    height and the fractions of the ground track where the level flight starts and ends
    (`detour`'s shape); the cruise is raised to the higher end when an end is above it."""
    top = np.maximum(corners[..., 0], np.maximum(p[..., 2], q[..., 2]))
    flat = np.abs(q[..., :2] - p[..., :2])
    t_in, t_out = corners[..., 1:2], corners[..., 2:3]
    pieces = np.zeros((*top.shape, 3, 3))
    pieces[..., 0, :2] = t_in * flat
    pieces[..., 0, 2] = top - p[..., 2]
    pieces[..., 1, :2] = (t_out - t_in) * flat
    pieces[..., 2, :2] = (1.0 - t_out) * flat
    pieces[..., 2, 2] = top - q[..., 2]
    return pieces


def detour_corners(
    p: FloatArray, q: FloatArray, pts: list[FloatArray]
) -> tuple[float, float, float]:
    """A `detour` polyline's cruise height and the fractions of the ground track p → q where
    its level flight starts and ends (for `over_the_top`)."""
    z = float(max(r[2] for r in pts))
    flat = float(np.linalg.norm(q[:2] - p[:2]))
    level = [r for r in pts if abs(float(r[2]) - z) < 1e-9] or [pts[0]]
    if flat < 1e-12:
        return z, 0.0, 1.0
    t = [float(np.linalg.norm(r[:2] - p[:2])) / flat for r in level]
    return z, min(t), max(t)


@dataclass(frozen=True, slots=True)
class LegTable:
    """Legs from every point of `src` (m, 3) to every point of `dst` (n, 3).

    `length` (m, n) in metres; `detours` holds the corners of each leg flown over the top
    (`detour_corners`: cruise height, where on the ground track the level flight starts and
    ends), keyed by (i, j); the other legs are the straight `dst − src`."""

    src: FloatArray
    dst: FloatArray
    length: FloatArray
    detours: dict[tuple[int, int], tuple[float, float, float]]

    def times(
        self,
        v_max: FloatArray,
        a_max: FloatArray,
        period: float,
        rise: float = 0.0,
        drop: float = 0.0,
        fastest: bool = False,
    ) -> NDArray[np.int64]:
        """(m, n) leg times in whole periods for a drone with limits v_max, a_max (3,).

        `rise` and `drop` (metres) are vertical moves timed apart (the take-off climb from
        the source, the landing flare to the destination): the leg is then flown from `rise`
        above the source to `drop` above the destination (a detour from there over the same
        cruise height, or over the higher end). A straight leg takes `rest_time`, a detour
        `travel_time` of its `over_the_top` pieces (the estimate of their summed per-axis
        travel, flown as one move: the NLP blends the corners); with `fastest`, both at
        `fastest_time`."""
        lift = np.array([0.0, 0.0, rise])
        sink = np.array([0.0, 0.0, drop])
        delta = (self.dst + sink)[None, :, :] - (self.src + lift)[:, None, :]
        secs = rest_time(delta, v_max, a_max, fastest)
        if self.detours:
            keys = sorted(self.detours)
            ii = np.array([k[0] for k in keys], dtype=np.int64)
            jj = np.array([k[1] for k in keys], dtype=np.int64)
            corners = np.array([self.detours[k] for k in keys], dtype=np.float64)
            pieces = over_the_top(self.src[ii] + lift, self.dst[jj] + sink, corners)
            secs[ii, jj] = travel_time(pieces, v_max, a_max, fastest)
        return periods(secs, period)


def leg_table(
    src: FloatArray, dst: FloatArray, obs: Obstacles, needed: NDArray[np.bool_] | None = None
) -> LegTable:
    """Lengths of all legs src × dst around the obstacles (chunked slab tests). Only the
    legs where `needed` (m, n) is True are checked against the obstacles; the others keep
    their straight length (for legs no candidate trip flies)."""
    m, n = src.shape[0], dst.shape[0]
    length = np.linalg.norm(dst[None, :, :] - src[:, None, :], axis=2)
    detours: dict[tuple[int, int], tuple[float, float, float]] = {}
    if obs.lo.shape[0] and m and n:
        in_src = np.all((obs.lo[None] <= src[:, None]) & (src[:, None] <= obs.hi[None]), axis=2)
        in_dst = np.all((obs.lo[None] <= dst[:, None]) & (dst[:, None] <= obs.hi[None]), axis=2)
        mask = np.ones((m, n), dtype=bool) if needed is None else needed
        ii, jj = np.nonzero(mask)
        chunk = max(1, 400_000 // max(1, obs.lo.shape[0]))
        for k in range(0, ii.size, chunk):
            a, b = ii[k : k + chunk], jj[k : k + chunk]
            hits = segments_hit(src[a], dst[b], obs.lo, obs.hi)
            hits &= ~(in_src[a] | in_dst[b])
            hit = hits.any(axis=1)
            for i, j in zip(a[hit].tolist(), b[hit].tolist(), strict=True):
                pts = detour(src[i], dst[j], obs)
                detours[(i, j)] = detour_corners(src[i], dst[j], pts)
                length[i, j] = float(np.linalg.norm(np.diff(np.stack(pts), axis=0), axis=1).sum())
    return LegTable(src, dst, length, detours)
