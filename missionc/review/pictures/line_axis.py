"""Distance along the power line: the axis of the profile picture.

Input: the scene (towers, targets). Output: the line's polyline in the horizontal plane
(tower centres chained from one end to the other, nearest first, so a bending line is
followed) and the projection of points onto it (arc length of the closest point). A
mission without towers uses the principal direction of its targets.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from missionc.review.build_data import Box2, FloatArray, Scene


@dataclass(frozen=True)
class LineAxis:
    """A polyline [M, 2] (east, north) and its cumulative length [M]."""

    points: FloatArray
    along: FloatArray

    def project(self, xy: FloatArray) -> FloatArray:
        """Arc length of the closest point of the polyline to each point [K, 2] → [K]."""
        a, b = self.points[:-1], self.points[1:]
        seg = b - a
        length2 = np.maximum(np.sum(seg**2, axis=1), 1e-12)
        rel = xy[:, None, :] - a[None, :, :]
        t = np.clip(np.sum(rel * seg[None], axis=2) / length2[None], 0.0, 1.0)
        closest = a[None] + t[:, :, None] * seg[None]
        dist = np.sum((xy[:, None, :] - closest) ** 2, axis=2)
        k = np.argmin(dist, axis=1)
        rows = np.arange(len(xy))
        out: FloatArray = self.along[k] + t[rows, k] * np.sqrt(length2[k])
        return out

    def box_range(self, box: Box2) -> tuple[float, float]:
        """The range of distance along the line a box covers (its four horizontal corners)."""
        corners = np.asarray(
            [[x, y] for x in (box.lo[0], box.hi[0]) for y in (box.lo[1], box.hi[1])]
        )
        s = self.project(corners)
        return float(s.min()), float(s.max())


def _chain(points: FloatArray) -> FloatArray:
    """Points ordered from the one farthest from their centroid, nearest neighbour next."""
    rest = list(range(len(points)))
    centre = points.mean(axis=0)
    cur = max(rest, key=lambda i: (float(np.sum((points[i] - centre) ** 2)), -i))
    order = [cur]
    rest.remove(cur)
    while rest:
        cur = min(rest, key=lambda i: (float(np.sum((points[i] - points[order[-1]]) ** 2)), i))
        order.append(cur)
        rest.remove(cur)
    return points[order]


def line_axis(scene: Scene) -> LineAxis:
    """The axis along the line of `scene`."""
    if len(scene.towers) >= 2:
        centres = np.asarray(
            [[(b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2] for _, b in scene.towers]
        )
        pts = _chain(centres)
        if pts[0, 0] > pts[-1, 0] or (pts[0, 0] == pts[-1, 0] and pts[0, 1] > pts[-1, 1]):
            pts = pts[::-1]
    else:
        boxes = [b for _, b in scene.targets] or [b for _, b in scene.stations]
        xy = np.asarray([[(b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2] for b in boxes])
        if len(xy) == 0:
            xy = np.zeros((1, 2))
        centre = xy.mean(axis=0)
        direction = np.array([1.0, 0.0])
        if len(xy) >= 2 and np.ptp(xy, axis=0).max() > 0:
            direction = np.linalg.svd(xy - centre)[2][0]
            if direction[0] < 0 or (direction[0] == 0 and direction[1] < 0):
                direction = -direction
        s = (xy - centre) @ direction
        pts = np.stack(
            [centre + s.min() * direction, centre + max(s.max(), s.min() + 1) * direction]
        )
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    return LineAxis(pts, np.concatenate(([0.0], np.cumsum(seg))))
