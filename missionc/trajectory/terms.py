"""Which margin terms a trajectory NLP carries.

Input: the current dense positions of the drones (the guess, later a solution) and the
clauses the NLP carries (workspace, obstacles and separation of each drone). Output:
`Terms`, the workspace faces, obstacle faces and pairs of drones worth constraining, as
boolean masks over samples. Only terms that can matter are kept: a workspace face the drone
comes within `near_workspace` of, an obstacle it comes within `near_obstacle` of (with the
face fixed: the one with the largest margin over each run of nearby samples, else per
sample), a pair of drones within Γ + `near_pair` of each other. The verifier checks all.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from missionc.ir.solid import distance, face_margins
from missionc.ir.stl import OutBox
from missionc.trajectory.clauses import NlpClauses

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class Nearness:
    near_workspace: float = 3.0
    near_obstacle: float = 3.0
    near_pair: float = 3.0
    reference_window: float = 30.0
    """s: how far before or after a sample its reference point is looked for
    (`aligned_reference`)."""


def aligned_reference(p: FloatArray, ref: FloatArray, mask: BoolArray, window: int) -> FloatArray:
    """For each masked sample of p [K, 3], the point of the reference path ref [K, 3] nearest
    to it among the reference's samples up to `window` before or after its run (elsewhere
    ref itself). The solution runs ahead of or behind its guess by seconds, and the face a
    path takes past an obstacle is a matter of where it passes, not when: a solution that
    crosses a wire some seconds before its guess does is read against the guess's crossing
    (over the top), not against where the guess then is (beside the line)."""
    out = ref.copy()
    for a, b in _runs(mask):
        lo, hi = max(0, a - window), min(ref.shape[0], b + window)
        cand = ref[lo:hi]
        d = np.sum((p[a:b, None, :] - cand[None, :, :]) ** 2, axis=2)
        out[a:b] = cand[np.argmin(d, axis=1)]
    return out


def near_solid(p: FloatArray, obs: OutBox, within: float) -> BoolArray:
    """Samples [K] within `within` of an obstacle's solid: its bounding box first (cheap,
    never farther than the solid), the solid's exact distance only there."""
    lo, hi = np.asarray(obs.box.lo), np.asarray(obs.box.hi)
    d = np.maximum(np.maximum(lo[None, :] - p, p - hi[None, :]), 0.0)
    close: BoolArray = np.sqrt(np.sum(d * d, axis=1)) < within
    if obs.solid is None or obs.solid.aligned or not close.any():
        return close
    idx = np.flatnonzero(close)
    close[idx] = distance(obs.solid, p[idx]) < within
    return close


def _runs(mask: BoolArray) -> list[tuple[int, int]]:
    """[start, end) of each run of True."""
    m = np.concatenate(([False], mask, [False])).astype(np.int8)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist(), strict=True))


def choose_faces(
    margins: FloatArray, mask: BoolArray, reference: FloatArray | None = None
) -> IntArray:
    """Face per sample (−1 where not masked): per run the face with the largest minimum
    margin when it is positive over the whole run. Else (the path enters the box, or no face
    clears the whole run) the faces of `reference` [K, 6], the margins of a path that goes
    around the box (the initial guess), chosen by the same rule where it clears the box:
    the best faces of a path inside the box can switch between opposite faces (below, then
    above), which no path can satisfy. Where the reference is inside too (or absent), the
    best face of each sample."""
    faces = np.full(margins.shape[0], -1, dtype=np.int64)
    for a, b in _runs(mask):
        worst = margins[a:b].min(axis=0)
        f = int(np.argmax(worst))
        if worst[f] > 0.0:
            faces[a:b] = f
            continue
        best = np.argmax(margins[a:b], axis=1)
        if reference is not None:
            ref = reference[a:b]
            ref_worst = ref.min(axis=0)
            g = int(np.argmax(ref_worst))
            if ref_worst[g] > 0.0:
                best = np.full(b - a, g, dtype=np.int64)
            else:
                best = np.where(ref.max(axis=1) > 0.0, np.argmax(ref, axis=1), best)
        faces[a:b] = best
    return faces


@dataclass
class Terms:
    """Masks per free drone: workspace faces at NLP samples [Kn, 6] (inside margins), obstacle
    faces at dense samples {obstacle index: faces [K] (−1 = none)}, pairs {(a, b): mask [K]}
    (b may be a drone held constant)."""

    workspace: dict[str, BoolArray] = field(default_factory=dict)
    obstacles: dict[str, dict[int, IntArray]] = field(default_factory=dict)
    pairs: dict[tuple[str, str], BoolArray] = field(default_factory=dict)

    def size(self) -> int:
        n = sum(int(m.sum()) for m in self.workspace.values())
        n += sum(int((f >= 0).sum()) for d in self.obstacles.values() for f in d.values())
        return n + sum(int(m.sum()) for m in self.pairs.values())


def update_terms(
    terms: Terms,
    clauses: NlpClauses,
    free: tuple[str, ...],
    dense: Mapping[str, FloatArray],
    nlp_stride: int,
    near: Nearness,
    threshold_scale: float = 1.0,
    reference: Mapping[str, FloatArray] | None = None,
    sample_period: float = 0.05,
) -> int:
    """Add the terms the positions `dense` (every drone, [K, 3]) come near; returns how many
    were added. Faces already chosen are kept; new obstacle faces fall back on the faces of
    the drone's `reference` positions [K, 3] (its initial guess, read where it passes
    nearest: `aligned_reference`) where `choose_faces` says."""
    window = max(1, round(near.reference_window / sample_period))
    added = 0
    for name in free:
        ws = clauses.workspace[name]
        lo, hi = np.asarray(ws.lo), np.asarray(ws.hi)
        p = dense[name]
        pn = p[::nlp_stride]
        inner = np.concatenate([pn - lo[None, :], hi[None, :] - pn], axis=1)[:, [0, 3, 1, 4, 2, 5]]
        new = inner < near.near_workspace * threshold_scale
        old = terms.workspace.get(name)
        if old is not None:
            added += int((new & ~old).sum())
            new = new | old
        else:
            added += int(new.sum())
        terms.workspace[name] = new
        per_obs = terms.obstacles.setdefault(name, {})
        ref = None if reference is None else reference.get(name)
        for q, obs in enumerate(clauses.obstacles.get(name, ())):
            close = near_solid(p, obs, near.near_obstacle * threshold_scale)
            faces = per_obs.get(q)
            if faces is None:
                faces = np.full(p.shape[0], -1, dtype=np.int64)
            fresh = close & (faces < 0)
            if fresh.any():
                ref_m = (
                    None
                    if ref is None
                    else face_margins(obs.exact, aligned_reference(p, ref, fresh, window))
                )
                chosen = choose_faces(face_margins(obs.exact, p), fresh, ref_m)
                faces = np.where(fresh, chosen, faces)
                added += int(fresh.sum())
                per_obs[q] = faces
    names = sorted(dense)
    for name in free:
        for other in names:
            if other == name or (other in free and other < name):
                continue
            gamma = clauses.radius(name, other)
            if gamma is None:
                continue
            key = (name, other)
            d = np.linalg.norm(dense[name] - dense[other], axis=1)
            new = d < gamma + near.near_pair * threshold_scale
            old = terms.pairs.get(key)
            if old is not None:
                added += int((new & ~old).sum())
                new = new | old
            else:
                added += int(new.sum())
            if new.any():
                terms.pairs[key] = new
    return added
