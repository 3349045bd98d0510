"""Which obstacles a box overlaps, for many boxes at once (the checker's MC204).

Input: boxes (the targets') and obstacle boxes. Output: per box, the indices of the
obstacles (in the given order) whose open interior overlaps it (`Box.intersects`).
A sweep along x: obstacles sorted by their lower x, each box tested only against those whose
x range can reach it, in NumPy; so 10,000 targets along a line of 40,000 wire pieces take a
fraction of a second instead of minutes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from missionc.ir.mission import Box


def box_overlaps(boxes: Sequence[Box], obstacles: Sequence[Box]) -> list[list[int]]:
    """Per box, every obstacle it overlaps, in the given order (see the module docstring)."""
    if not obstacles:
        return [[] for _ in boxes]
    lo = np.array([o.lo for o in obstacles], dtype=np.float64)
    hi = np.array([o.hi for o in obstacles], dtype=np.float64)
    order = np.argsort(lo[:, 0], kind="stable")
    lo, hi = lo[order], hi[order]
    widest = float(np.max(hi[:, 0] - lo[:, 0])) * (1 + 1e-9) + 1e-9  # rounding kept in
    out: list[list[int]] = []
    for b in boxes:
        blo, bhi = np.asarray(b.lo), np.asarray(b.hi)
        # candidates: lo.x < b.hi.x, and lo.x > b.lo.x - widest (else hi.x <= b.lo.x)
        first = int(np.searchsorted(lo[:, 0], blo[0] - widest, side="left"))
        last = int(np.searchsorted(lo[:, 0], bhi[0], side="left"))
        c_lo, c_hi = lo[first:last], hi[first:last]
        hit = np.all(c_lo < bhi, axis=1) & np.all(blo < c_hi, axis=1)
        found = order[first:last][hit]
        out.append(sorted(int(i) for i in found))
    return out
