"""Leg geometry and leg times of the assignment stage.

Input: points (station centres, pads, target centres, home centres) and the mission's
obstacle boxes. Output: leg lengths (metres) around the obstacles and leg times in whole
periods T, from the per-axis estimate of METHOD.md (Mueller–Hehn–D'Andrea primitives).

A leg is the straight segment when it clears every obstacle box expanded by `DETOUR_MARGIN`;
otherwise it climbs vertically to a cruise height above every box it would cross, flies
level and descends ("over the top"), raising the cruise height until all three segments
clear the boxes. The time of a detoured leg is the per-axis estimate of its summed per-axis
travel (the axes move together, as in the straight case). No leg is timed below
`fastest_time`, the rest-to-rest flight the trajectory's primitives can achieve at best (the
estimate's acceleration term is below it on short legs at low acceleration limits).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

# The clock's and the vehicle's leg-time estimate, named here for the assignment's modules.
from missionc.vehicle.clock import periods as periods
from missionc.vehicle.legtime import axis_time as axis_time

FloatArray = NDArray[np.float64]

DETOUR_MARGIN = 0.1
"""Default metres kept between a detour and the obstacle box it goes over (the boxes of
towers and wires already include their clearance)."""

STEP_DV = 15.0 / 8.0 * math.sqrt(3.0) / 5.0
"""Largest velocity change per period of the trajectory's primitives, in units of a_max·T
(v_k = v_{k−1} + (15/8)·δ/T with |δ| ≤ a_max·T²·√3/5)."""


def fastest_time(delta: FloatArray, v_max: FloatArray, a_max: FloatArray) -> FloatArray:
    """Seconds to move |delta| (…, 3) per axis from rest to rest at best, maximum over the axes:
    the trapezoid profile at v_max with the primitives' largest acceleration
    `STEP_DV`·a_max (what the trajectory NLP can fly; `axis_time` is an estimate above it)."""
    d = np.abs(delta)
    acc = STEP_DV * a_max
    cruise = d >= v_max * v_max / acc
    with np.errstate(invalid="ignore"):
        t = np.where(cruise, d / v_max + v_max / acc, 2.0 * np.sqrt(d / acc))
    return np.asarray(t.max(axis=-1), dtype=np.float64)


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


def _contains(obs: Obstacles, p: FloatArray) -> NDArray[np.bool_]:
    """Boxes whose closed expanded extent holds p (ignored for legs from or to p)."""
    return np.asarray(np.all((obs.lo <= p) & (p <= obs.hi), axis=1), dtype=bool)


def detour(p: FloatArray, q: FloatArray, obs: Obstacles) -> list[FloatArray]:
    """The polyline from p to q over the top of the boxes the straight segment crosses."""
    keep = ~(_contains(obs, p) | _contains(obs, q))
    obs = Obstacles(obs.lo[keep], obs.hi[keep], obs.top)
    hit = segments_hit(p[None], q[None], obs.lo, obs.hi)[0]
    if not hit.any():
        return [p, q]
    z = max(float(obs.hi[hit, 2].max()) + 1e-6, float(p[2]), float(q[2]))
    for _ in range(len(obs.lo) + 1):
        a = np.array([p[0], p[1], z])
        b = np.array([q[0], q[1], z])
        segs_p = np.stack([p, a, b])
        segs_q = np.stack([a, b, q])
        hits = segments_hit(segs_p, segs_q, obs.lo, obs.hi)
        if not hits.any():
            break
        z = max(z, float(obs.hi[hits.any(axis=0), 2].max()) + 1e-6)
    pts = [p]
    for r in (a, b):
        if float(np.linalg.norm(r - pts[-1])) > 1e-9:
            pts.append(r)
    pts.append(q)
    return pts


@dataclass(frozen=True, slots=True)
class LegTable:
    """Legs from every point of `src` (m, 3) to every point of `dst` (n, 3).

    `length` (m, n) in metres; `deltas` holds per-axis |Δ| of each segment of the detoured
    legs, keyed by (i, j); straight legs use `dst − src`."""

    src: FloatArray
    dst: FloatArray
    length: FloatArray
    detours: dict[tuple[int, int], FloatArray]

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
        above the source to `drop` above the destination. With `fastest`, the times are
        `fastest_time`; else the `axis_time` estimate, but never below `fastest_time` (the
        estimate's acceleration term is below what the primitives can fly)."""

        def time_of(d: FloatArray, v: FloatArray, a: FloatArray) -> FloatArray:
            quick = fastest_time(d, v, a)
            return quick if fastest else np.maximum(axis_time(d, v, a), quick)

        delta = self.dst[None, :, :] - self.src[:, None, :]
        delta[..., 2] += drop - rise
        secs = time_of(delta, v_max, a_max)
        for (i, j), segs in sorted(self.detours.items()):
            total = segs.sum(axis=0)
            total[2] = max(0.0, float(total[2]) - rise - drop)
            secs[i, j] = float(time_of(total, v_max, a_max))
        return periods(secs, period)


def leg_table(
    src: FloatArray, dst: FloatArray, obs: Obstacles, needed: NDArray[np.bool_] | None = None
) -> LegTable:
    """Lengths of all legs src × dst around the obstacles (chunked slab tests). Only the
    legs where `needed` (m, n) is True are checked against the obstacles; the others keep
    their straight length (for legs no candidate trip flies)."""
    m, n = src.shape[0], dst.shape[0]
    length = np.linalg.norm(dst[None, :, :] - src[:, None, :], axis=2)
    detours: dict[tuple[int, int], FloatArray] = {}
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
                segs = np.abs(np.diff(np.stack(pts), axis=0))
                detours[(i, j)] = segs
                length[i, j] = float(np.linalg.norm(segs, axis=1).sum())
    return LegTable(src, dst, length, detours)
