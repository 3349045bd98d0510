"""Oriented boxes: obstacles turned in space, and their margins.

An `OrientedBox` is the set of points p with lo ≤ R·p ≤ hi, where the rows of R (`axes`)
are the box's own axes in the local east-north-up frame (orthonormal): a box turned so that
a wire piece, a tower or a cross-arm is bounded in its own frame, whatever the line's
heading, bend or slope. With R = I it is the axis-aligned box [lo, hi] (`missionc.ir.mission.Box`),
with the same numbers, so an axis-aligned obstacle's margins are computed exactly as a box's.

Every margin of an obstacle is read from here (the verifier's exact predicates, the
trajectory NLP's face rows, the safety check between samples, the checker's feasibility
tests): face f = 2i is the lower face of axis i, outside margin lo_i − a_i·p; face 2i + 1
the upper one, a_i·p − hi_i. Each is linear in p, so the NLP keeps linear rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Vec3 = tuple[float, float, float]

IDENTITY: tuple[Vec3, Vec3, Vec3] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
ORTHONORMAL_TOLERANCE = 1e-6
"""How far the axes' dot products may be from 0 and 1 (generated axes are rounded)."""
OVERLAP_TOLERANCE = 1e-9
"""m: projections that overlap by less than this touch (rounding of rotated corners)."""


def _dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@dataclass(frozen=True, slots=True)
class OrientedBox:
    """The points p with lo ≤ R·p ≤ hi; R's rows `axes` are orthonormal (see the module
    docstring). `lo` and `hi` are coordinates along the box's own axes."""

    axes: tuple[Vec3, Vec3, Vec3]
    lo: Vec3
    hi: Vec3

    def __post_init__(self) -> None:
        if len(self.axes) != 3 or any(len(a) != 3 for a in self.axes):
            raise ValueError("an oriented box has three axes of three coordinates")
        if len(self.lo) != 3 or len(self.hi) != 3:
            raise ValueError("an oriented box has three coordinates per corner")
        if any(a > b for a, b in zip(self.lo, self.hi, strict=True)):
            raise ValueError(f"oriented box min {self.lo} exceeds max {self.hi}")
        for i in range(3):
            for j in range(i, 3):
                want = 1.0 if i == j else 0.0
                if abs(_dot(self.axes[i], self.axes[j]) - want) > ORTHONORMAL_TOLERANCE:
                    raise ValueError("the axes of an oriented box must be orthonormal")

    @staticmethod
    def axis_aligned(lo: Vec3, hi: Vec3) -> OrientedBox:
        """The axis-aligned box [lo, hi] as an oriented box (R = I, the same numbers)."""
        return OrientedBox(IDENTITY, lo, hi)

    @property
    def aligned(self) -> bool:
        """True when the axes are east, north, up (an axis-aligned box)."""
        return self.axes == IDENTITY

    @property
    def half(self) -> Vec3:
        return (
            (self.hi[0] - self.lo[0]) / 2,
            (self.hi[1] - self.lo[1]) / 2,
            (self.hi[2] - self.lo[2]) / 2,
        )

    @property
    def center(self) -> Vec3:
        """The centre in the local ENU frame (Rᵀ of the centre in the box's coordinates)."""
        c = [(a + b) / 2 for a, b in zip(self.lo, self.hi, strict=True)]
        return (
            sum(self.axes[i][0] * c[i] for i in range(3)),
            sum(self.axes[i][1] * c[i] for i in range(3)),
            sum(self.axes[i][2] * c[i] for i in range(3)),
        )

    def corners(self) -> tuple[Vec3, ...]:
        """The eight corners in the local ENU frame."""
        out: list[Vec3] = []
        for qx in (self.lo[0], self.hi[0]):
            for qy in (self.lo[1], self.hi[1]):
                for qz in (self.lo[2], self.hi[2]):
                    q = (qx, qy, qz)
                    out.append(
                        (
                            sum(self.axes[i][0] * q[i] for i in range(3)),
                            sum(self.axes[i][1] * q[i] for i in range(3)),
                            sum(self.axes[i][2] * q[i] for i in range(3)),
                        )
                    )
        return tuple(out)

    def bounds(self) -> tuple[Vec3, Vec3]:
        """Lower and upper corner of the axis-aligned bounding box (lo and hi themselves
        when aligned)."""
        if self.aligned:
            return self.lo, self.hi
        pts = self.corners()
        lo = [min(p[j] for p in pts) for j in range(3)]
        hi = [max(p[j] for p in pts) for j in range(3)]
        return (lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])

    def contains(self, p: Vec3) -> bool:
        return all(self.lo[i] <= _dot(self.axes[i], p) <= self.hi[i] for i in range(3))


def rotation(solid: OrientedBox) -> FloatArray:
    """R [3, 3]: the rows are the box's axes."""
    return np.asarray(solid.axes, dtype=np.float64)


def local_points(solid: OrientedBox, p: FloatArray) -> FloatArray:
    """Points [K, 3] in the box's own coordinates R·p (the points themselves when aligned)."""
    pts = np.asarray(p, dtype=np.float64)
    if solid.aligned:
        return pts
    out: FloatArray = pts @ rotation(solid).T
    return out


def face_margins(solid: OrientedBox, p: FloatArray) -> FloatArray:
    """Outside margins [K, 6] of the six faces: face 2i is lo_i − a_i·p, face 2i+1 is
    a_i·p − hi_i."""
    q = local_points(solid, p)
    lo, hi = np.asarray(solid.lo), np.asarray(solid.hi)
    m = np.empty((q.shape[0], 6))
    m[:, 0::2] = lo[None, :] - q
    m[:, 1::2] = q - hi[None, :]
    return m


def outside_margin(solid: OrientedBox, p: FloatArray) -> FloatArray:
    """max over the faces of the outside margins [K] (the robustness of being outside;
    minus the depth inside)."""
    out: FloatArray = face_margins(solid, p).max(axis=1)
    return out


def distance(solid: OrientedBox, p: FloatArray) -> FloatArray:
    """Euclidean distance [K] from points to the box (0 inside)."""
    q = local_points(solid, p)
    lo, hi = np.asarray(solid.lo), np.asarray(solid.hi)
    d = np.maximum(np.maximum(lo[None, :] - q, q - hi[None, :]), 0.0)
    out: FloatArray = np.sqrt(np.sum(d * d, axis=1))
    return out


def face_plane(solid: OrientedBox, face: int) -> tuple[FloatArray, float]:
    """(n, b) of a face: its outside margin is n·p − b (n a unit normal pointing out)."""
    i, side = divmod(face, 2)
    a = np.asarray(solid.axes[i], dtype=np.float64)
    return (a, solid.hi[i]) if side else (-a, -solid.lo[i])


def _interval(axis: FloatArray, corners: FloatArray) -> tuple[float, float]:
    proj = corners @ axis
    return float(proj.min()), float(proj.max())


def solids_overlap(a: OrientedBox, b: OrientedBox) -> bool:
    """True when the open interiors of the two boxes overlap (touching faces do not count):
    the separating-axis test on the 15 axes of two boxes."""
    ca = np.asarray(a.corners(), dtype=np.float64)
    cb = np.asarray(b.corners(), dtype=np.float64)
    ra, rb = rotation(a), rotation(b)
    axes = [*ra, *rb]
    for u in ra:
        for v in rb:
            w = np.cross(u, v)
            n = float(np.linalg.norm(w))
            if n > 1e-9:
                axes.append(w / n)
    for axis in axes:
        lo_a, hi_a = _interval(axis, ca)
        lo_b, hi_b = _interval(axis, cb)
        if hi_a <= lo_b + OVERLAP_TOLERANCE or hi_b <= lo_a + OVERLAP_TOLERANCE:
            return False
    return True
