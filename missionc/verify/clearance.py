"""How close the drones come to each kind of obstacle: the verdict's clearance table.

Input: a mission and the drones' positions [K, 3] at common times [K]. Output: per obstacle
kind present in the mission (box, tower, wire, conductor, cross-arm, ground) a `Clearance`:
the smallest outside margin of any drone from any obstacle of that kind over the samples
(its exact solid, `missionc.ir.solid`), which obstacle, which drone, when. The obs clauses
of the verdict say whether the drones kept clear; this says of what, and by how much, so a
review sees the distance kept from the energised conductors apart from that to the wire the
drones work on.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Mission
from missionc.ir.solid import outside_margin
from missionc.ir.verdict import Clearance

FloatArray = NDArray[np.float64]

REACH = 50.0
"""m: samples farther than this from an obstacle's bounding box are not measured (a kind no
drone comes that close to reports the nearest bounding-box distance instead)."""


def clearances(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> tuple[Clearance, ...]:
    """The clearance of every obstacle kind (see the module docstring), by kind."""
    best: dict[str, Clearance] = {}
    for name in sorted(positions):
        p = np.asarray(positions[name], dtype=np.float64)
        for o in mission.obstacles:
            lo, hi = np.asarray(o.box.lo), np.asarray(o.box.hi)
            gap = np.sqrt(np.sum(np.maximum(np.maximum(lo - p, p - hi), 0.0) ** 2, axis=1))
            kind = o.kind.value
            k_box = int(np.argmin(gap))
            near = np.flatnonzero(gap < REACH)
            if near.size:
                m = outside_margin(o.solid, p[near])
                j = int(np.argmin(m))
                margin, k = float(m[j]), int(near[j])
            else:  # only the bounding box's distance: at most the solid's
                margin, k = float(gap[k_box]), k_box
            if kind not in best or margin < best[kind].margin:
                best[kind] = Clearance(kind, margin, o.name, name, float(times[k]))
    return tuple(best[k] for k in sorted(best) if math.isfinite(best[k].margin))
