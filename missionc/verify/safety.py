"""Safety of sampled paths, between the samples too.

Input: a mission and, per drone, positions [K, 3] at common times [K] (any path: the
optimised primitives sampled at T_s, or an autopilot's straight legs). Between consecutive
samples the drone is assumed to move on the straight segment. Output: diagnostics for

- MC406 leaving the workspace (a box is convex: checking the samples is exact),
- MC402 entering an obstacle's interior (exact segment/box slab test on every segment, in
  the frame of the obstacle's solid when it is turned, so a segment that cuts a corner
  while both its samples are outside is caught),
- MC405 two drones closer than Γ_dis (closest approach within each sample interval, with
  both drones moving linearly over it).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic
from missionc.ir.mission import Box, Mission
from missionc.ir.solid import local_points
from missionc.vehicle.separation import closest_approach

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class BoxEntry:
    """Segments a→b that enter a box's open interior: mask [M], entry/exit fractions [M]."""

    hit: BoolArray
    t_in: FloatArray
    t_out: FloatArray


def segment_box_entry(a: FloatArray, b: FloatArray, lo: FloatArray, hi: FloatArray) -> BoxEntry:
    """Exact slab test of segments a[i] → b[i] ([M, 3]) against the open box (lo, hi).

    A segment hits when some point a + τ(b − a), τ in [0, 1], is strictly inside the box."""
    d = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo[None, :] - a) / d
        t2 = (hi[None, :] - a) / d
    flat = d == 0.0
    inside = (a > lo[None, :]) & (a < hi[None, :])
    near = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
    far = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
    t_in = np.max(near, axis=1)
    t_out = np.min(far, axis=1)
    hit = (t_in < t_out) & (t_in < 1.0) & (t_out > 0.0)
    return BoxEntry(hit, np.clip(t_in, 0.0, 1.0), np.clip(t_out, 0.0, 1.0))


def box_depth(p: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
    """Signed depth inside a box: min over the six faces of (p − lo, hi − p); [M, 3] → [M]."""
    depth: FloatArray = np.minimum(np.min(p - lo[None, :], axis=1), np.min(hi[None, :] - p, axis=1))
    return depth


def _lo_hi(box: Box) -> tuple[FloatArray, FloatArray]:
    return np.asarray(box.lo, dtype=np.float64), np.asarray(box.hi, dtype=np.float64)


def _intervals(mask: BoolArray) -> int:
    """Number of runs of True in a boolean vector."""
    m = mask.astype(np.int8)
    return int(np.sum(np.diff(np.concatenate(([0], m))) == 1))


def check_workspace(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> list[Diagnostic]:
    lo, hi = _lo_hi(mission.workspace)
    out: list[Diagnostic] = []
    for name in sorted(positions):
        p = np.asarray(positions[name], dtype=np.float64)
        depth = box_depth(p, lo, hi)
        bad = depth < 0.0
        if bad.any():
            k = int(np.argmin(depth))
            out.append(
                Diagnostic(
                    "MC406",
                    f"drone `{name}` leaves the workspace at t = {times[k]:.2f} s "
                    f"(by {-depth[k]:.3f} m, {_intervals(bad)} excursion(s))",
                    mission.drone(name).span if _has_drone(mission, name) else mission.span,
                    hint="enlarge the workspace or move the targets and stations inside it",
                )
            )
    return out


def check_obstacles(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    for name in sorted(positions):
        p = np.asarray(positions[name], dtype=np.float64)
        if p.shape[0] < 2:
            segs_a, segs_b, t0, dt = p, p, times[:1], np.zeros(1)
        else:
            segs_a, segs_b, t0, dt = p[:-1], p[1:], times[:-1], np.diff(times)
        seg_lo, seg_hi = np.minimum(segs_a, segs_b), np.maximum(segs_a, segs_b)
        for obs in mission.obstacles:
            # only segments that reach into the bounding box can enter the solid
            b_lo, b_hi = _lo_hi(obs.box)
            near = np.all((seg_lo < b_hi[None, :]) & (seg_hi > b_lo[None, :]), axis=1)
            if not near.any():
                continue
            sel = np.flatnonzero(near)
            solid = obs.solid
            lo, hi = np.asarray(solid.lo, dtype=np.float64), np.asarray(solid.hi, dtype=np.float64)
            # in the solid's own frame (a rotation: segments stay segments, depths distances)
            qa, qb = local_points(solid, segs_a[sel]), local_points(solid, segs_b[sel])
            entry = segment_box_entry(qa, qb, lo, hi)
            if not entry.hit.any():
                continue
            mid = 0.5 * (entry.t_in + entry.t_out)
            pts = qa + mid[:, None] * (qb - qa)
            depth = np.where(entry.hit, box_depth(pts, lo, hi), -np.inf)
            k = int(np.argmax(depth))
            t_hit = float(t0[sel[k]] + mid[k] * dt[sel[k]])
            both_out = bool(box_depth(qa[k : k + 1], lo, hi)[0] <= 0.0) and bool(
                box_depth(qb[k : k + 1], lo, hi)[0] <= 0.0
            )
            where = " between samples" if both_out else ""
            hits = np.zeros(segs_a.shape[0], dtype=bool)
            hits[sel] = entry.hit
            out.append(
                Diagnostic(
                    "MC402",
                    f"drone `{name}` enters obstacle `{obs.name}`{where} at t = {t_hit:.2f} s "
                    f"(depth {depth[k]:.3f} m, {_intervals(hits)} crossing(s))",
                    obs.span,
                    hint="raise the robustness margin ε, add a clearance to the obstacle, "
                    "or shorten the sample period",
                )
            )
    return out


def check_separation(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> list[Diagnostic]:
    gamma = mission.safety.separation
    names = sorted(positions)
    out: list[Diagnostic] = []
    for i, a in enumerate(names):
        pa = np.asarray(positions[a], dtype=np.float64)
        for b in names[i + 1 :]:
            r = pa - np.asarray(positions[b], dtype=np.float64)
            if r.shape[0] < 2:
                dist, tau = np.sqrt(np.sum(r * r, axis=1)), np.zeros(r.shape[0])
                t_seg, dt = times[:1], np.zeros(1)
            else:
                dist, tau = closest_approach(r[:-1], r[1:])
                t_seg, dt = times[:-1], np.diff(times)
            bad = dist < gamma
            if not bad.any():
                continue
            k = int(np.argmin(dist))
            t_min = float(t_seg[k] + tau[k] * dt[k])
            out.append(
                Diagnostic(
                    "MC405",
                    f"drones `{a}` and `{b}` come {dist[k]:.3f} m apart at t = {t_min:.2f} s, "
                    f"closer than the separation {gamma:g} m ({_intervals(bad)} time(s))",
                    mission.drone(a).span if _has_drone(mission, a) else mission.span,
                    hint="give the drones different stations or times, or lower the separation",
                )
            )
    return out


def _has_drone(mission: Mission, name: str) -> bool:
    return any(d.name == name for d in mission.drones)


def check_safety(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> list[Diagnostic]:
    """Workspace, obstacles and separation of sampled paths (linear between samples).

    Input: common sample times [K] and per-drone positions [K, 3]. Output: diagnostics
    (empty when the paths are safe), ordered by check then drone name."""
    t = np.asarray(times, dtype=np.float64)
    for name, p in positions.items():
        if np.asarray(p).shape != (t.shape[0], 3):
            raise ValueError(f"positions of `{name}` must have shape ({t.shape[0]}, 3)")
    return (
        check_workspace(mission, t, positions)
        + check_obstacles(mission, t, positions)
        + check_separation(mission, t, positions)
    )
