"""Feasibility before solving: geometry the trajectory stage could only fail on, minutes later.

Input: a checked Mission IR. Output: diagnostics, each with the numbers and a hint:
- MC221 a hold box with no point that is ε inside it and ε + the path tolerance away from
  every obstacle (the trajectory NLP's margins: ρ ≥ ε for the hold, for the obstacles after
  the room the autopilot's straight legs need);
- MC222 a take-off or landing column (the firmware's vertical climb over a pad, its descent
  over a landing spot) that passes closer to an obstacle than ε + the path tolerance;
- MC223 a target no drone can reach within its limits: no point of its hold box is ε inside
  it and ε + the path tolerance inside the workspace (the drones' flight envelope).

Each test is a certificate, never a guess: `hold_room` bounds the best margin a drone can
keep in a hold box from above (every margin is 1-Lipschitz, so a cell's centre value plus
its half-diagonal bounds the cell: branch and bound to `ROOM_RESOLUTION`), and a column is
only reported when a height the drone must pass is too close on the column's whole width.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic
from missionc.ir.mission import Box, Mission, Obstacle, Target
from missionc.ir.solid import outside_margin
from missionc.vehicle.autopilot_path import autopilot_margin, column_half_width
from missionc.vehicle.takeoff_landing import climb_point, flare_point, landing_spot

FloatArray = NDArray[np.float64]

ROOM_RESOLUTION = 0.005
"""m: `hold_room` stops refining when its bounds are this close."""
RAISE_STEP = 0.05
"""m: the steps of the `powerline.hold.above` a hint proposes."""
RAISE_LIMIT = 5.0
"""m: the largest raise of a hold box a hint looks for."""
COLUMN_STEP = 0.02
"""m: heights of a column checked."""
COLUMN_REACH = 3.0
"""m: obstacles farther than this from a column (their bounding boxes) are not checked."""


@dataclass(frozen=True, slots=True)
class Room:
    """The best margin a drone can keep in a hold box: `low` ≤ best ≤ `high`, reached near
    `point`, what limits it there (`hold`, `workspace` or an obstacle's name) and the
    obstacle nearest there (None without obstacles near the box)."""

    low: float
    high: float
    point: tuple[float, float, float]
    limit: str
    obstacle: str | None = None


class ObstacleIndex:
    """The obstacles' bounding boxes as arrays, to find those near a box at once."""

    def __init__(self, obstacles: Sequence[Obstacle]) -> None:
        self.obstacles = tuple(obstacles)
        self.lo = np.asarray([o.box.lo for o in obstacles], dtype=np.float64).reshape(-1, 3)
        self.hi = np.asarray([o.box.hi for o in obstacles], dtype=np.float64).reshape(-1, 3)

    def near(self, box: Box, reach: float) -> list[Obstacle]:
        """The obstacles whose bounding boxes come closer than `reach` to `box`."""
        gap = np.maximum(
            np.maximum(
                self.lo - np.asarray(box.hi)[None, :], np.asarray(box.lo)[None, :] - self.hi
            ),
            0.0,
        )
        close = np.flatnonzero(np.sqrt(np.sum(gap * gap, axis=1)) < reach)
        return [self.obstacles[int(k)] for k in close]


class _Margins:
    """min(inside the hold box, inside the workspace less tol, outside each nearby obstacle
    less tol) at points [K, 3], and the name of the smallest term."""

    def __init__(self, box: Box, ws: Box, index: ObstacleIndex, tol: float) -> None:
        self.lo, self.hi = np.asarray(box.lo), np.asarray(box.hi)
        self.ws_lo, self.ws_hi = np.asarray(ws.lo) + tol, np.asarray(ws.hi) - tol
        # an outside margin is at least the distance to the bounding box over √3: farther
        # obstacles never limit below the hold's own margin
        reach = (float(np.min(self.hi - self.lo)) / 2 + tol) * math.sqrt(3.0)
        self.obstacles = index.near(box, reach)
        self.tol = tol

    def terms(self, p: FloatArray) -> FloatArray:
        """[K, 2 + O]: hold, workspace, then each nearby obstacle."""
        hold = np.minimum(p - self.lo, self.hi - p).min(axis=1)
        ws = np.minimum(p - self.ws_lo, self.ws_hi - p).min(axis=1)
        cols = [hold, ws] + [outside_margin(o.solid, p) - self.tol for o in self.obstacles]
        return np.stack(cols, axis=1)

    def name(self, j: int) -> str:
        return "hold" if j == 0 else "workspace" if j == 1 else self.obstacles[j - 2].name


def _grid(lo: FloatArray, hi: FloatArray, n: int) -> FloatArray:
    """The centres [n³, 3] of an n × n × n grid of cells over the box [lo, hi]."""
    g = (np.arange(n) + 0.5) / n
    axes = (lo[i] + g * (hi[i] - lo[i]) for i in range(3))
    return np.stack(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T


def hold_room(box: Box, ws: Box, obstacles: Sequence[Obstacle] | ObstacleIndex, tol: float) -> Room:
    """Bounds on max over p in `box` of min(inside `box`, inside `ws` − tol, outside each
    obstacle − tol) (see the module docstring)."""
    index = obstacles if isinstance(obstacles, ObstacleIndex) else ObstacleIndex(obstacles)
    m = _Margins(box, ws, index, tol)
    n = 4
    cells = _grid(m.lo, m.hi, n)
    half = (m.hi - m.lo) / n / 2
    best_v, best_p, best_j = -np.inf, cells[0], 0
    while True:
        t = m.terms(cells)
        v = t.min(axis=1)
        k = int(np.argmax(v))
        if v[k] > best_v:
            best_v, best_p, best_j = float(v[k]), cells[k], int(np.argmin(t[k]))
        radius = float(np.linalg.norm(half))
        upper = v + radius
        keep = upper > best_v + ROOM_RESOLUTION  # the others cannot beat best + resolution
        if not keep.any() or radius < ROOM_RESOLUTION / 2:
            high = max(best_v + ROOM_RESOLUTION, float(upper[keep].max()) if keep.any() else 0.0)
            break
        cells = cells[keep]
        if cells.shape[0] > 50_000:  # refine the most promising cells only
            cells = cells[np.argsort(-upper[keep])[:50_000]]
        half = half / 2
        offsets = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        cells = (cells[:, None, :] + offsets[None, :, :] * half[None, None, :]).reshape(-1, 3)
    p = (float(best_p[0]), float(best_p[1]), float(best_p[2]))
    t = m.terms(best_p[None, :])[0]
    nearest = m.name(2 + int(np.argmin(t[2:]))) if t.size > 2 else None
    return Room(best_v, high, p, m.name(best_j), nearest)


def _raised(box: Box, dz: float) -> Box:
    return Box((box.lo[0], box.lo[1], box.lo[2] + dz), (box.hi[0], box.hi[1], box.hi[2] + dz))


def _raise_needed(
    box: Box, ws: Box, obstacles: ObstacleIndex, tol: float, eps: float
) -> float | None:
    """The smallest raise (in `RAISE_STEP`s, up to `RAISE_LIMIT`) that gives the box room."""
    for k in range(1, int(RAISE_LIMIT / RAISE_STEP) + 1):
        dz = k * RAISE_STEP
        if hold_room(_raised(box, dz), ws, obstacles, tol).low >= eps:
            return dz
    return None


def _hold_hint(t: Target, dz: float | None, obstacle: Obstacle | None, generated: bool) -> str:
    if dz is None:
        what = f"obstacle `{obstacle.name}`" if obstacle else "the obstacles"
        return f"move the target away from {what}, or lower `safety.epsilon`"
    if generated and t.wire_point is not None:
        above = t.box.center[2] - t.wire_point[2]
        return f"raise `powerline.hold.above` to {above + dz:.2f} m (it is {above:.2f} m)"
    return f"move the target {dz:.2f} m up, or away from the obstacle"


def _hold_diagnostics(mission: Mission, eps: float, tol: float) -> list[Diagnostic]:
    """MC221 (an obstacle leaves no room) and MC223 (the hold box or the workspace does)."""
    out: list[Diagnostic] = []
    by_name = {o.name: o for o in mission.obstacles}
    index = ObstacleIndex(mission.obstacles)
    for t in mission.targets:
        quick = _Margins(t.box, mission.workspace, index, tol)
        lo, hi = np.asarray(t.box.lo), np.asarray(t.box.hi)
        if quick.terms(_grid(lo, hi, 3)).min(axis=1).max() >= eps:
            continue  # a point of the box keeps every margin: room enough
        room = hold_room(t.box, mission.workspace, index, tol)
        if room.high >= eps:
            continue
        alone = hold_room(t.box, mission.workspace, (), tol)  # without the obstacles
        ob = by_name.get(room.obstacle or "")
        if ob is not None and alone.low >= eps:  # the obstacles take the room
            dz = _raise_needed(t.box, mission.workspace, index, tol, eps)
            out.append(
                Diagnostic(
                    "MC221",
                    f"the hold box of target `{t.name}` leaves at most {room.high:.3f} m of "
                    f"margin: a drone ε = {eps:g} m inside it comes closer to obstacle "
                    f"`{ob.name}` ({ob.kind.value}) than ε + path tolerance = "
                    f"{eps + tol:.2f} m",
                    t.span,
                    hint=_hold_hint(t, dz, ob, t.line_index is not None),
                )
            )
            continue
        thin = min(t.box.size) < 2 * eps
        why = (
            f"the box is {min(t.box.size):.2f} m thin, less than 2·ε"
            if thin
            else f"the workspace's faces leave no point ε + path tolerance = {eps + tol:.2f} m "
            "inside it"
        )
        out.append(
            Diagnostic(
                "MC223",
                f"no drone can reach target `{t.name}` within its limits: {why} "
                f"(best margin at most {alone.high:.3f} m, ε = {eps:g} m)",
                t.span,
                hint="enlarge the hold box"
                if thin
                else "enlarge the workspace around the target, or move the target inside it",
            )
        )
    return out


def _column_margin(
    mission: Mission, bottom: tuple[float, float, float], top: float, tol: float
) -> tuple[float, float, str]:
    """Over the heights of a column from `bottom` up to `top`: the smallest margin (the
    clearance of the obstacles less tol, on the centreline), its height and obstacle."""
    zs = np.arange(bottom[2], top + COLUMN_STEP / 2, COLUMN_STEP)
    p = np.column_stack([np.full(zs.size, bottom[0]), np.full(zs.size, bottom[1]), zs])
    best = (math.inf, bottom[2], "")
    reach = Box(
        (bottom[0] - COLUMN_REACH, bottom[1] - COLUMN_REACH, bottom[2] - COLUMN_REACH),
        (bottom[0] + COLUMN_REACH, bottom[1] + COLUMN_REACH, top + COLUMN_REACH),
    )
    for o in mission.obstacles:
        if not o.box.intersects(reach):
            continue
        m = outside_margin(o.solid, p) - tol
        k = int(np.argmin(m))
        if m[k] < best[0]:
            best = (float(m[k]), float(zs[k]), o.name)
    return best


def _column_diagnostics(mission: Mission, eps: float, tol: float) -> list[Diagnostic]:
    """MC222: the take-off column over every pad (at the drone), the landing column over
    every landing spot of every drone at every station (at the station); one finding per
    station, kind of column and obstacle."""
    out: list[Diagnostic] = []
    w = column_half_width(mission) * math.sqrt(2.0)  # the drone keeps within w of the axis
    found: set[tuple[str, str, str]] = set()
    for d in mission.drones:
        # over its own pad the drone takes off and lands: one column up to the higher top
        pad_top = max(climb_point(mission, d.pad)[2], flare_point(mission, d.pad)[2])
        columns = [("take-off", d.start, d.pad, pad_top, d.span)]
        for st in mission.stations:
            spot = landing_spot(mission, d, st.name)
            if st.name != d.start:
                columns.append(("landing", st.name, spot, flare_point(mission, spot)[2], st.span))
        for what, station, spot, top, span in columns:
            margin, z, name = _column_margin(mission, spot, top, tol)
            if margin + w >= eps or (station, what, name) in found:
                continue
            found.add((station, what, name))
            gap = margin + tol
            where = (
                f"through obstacle `{name}` at {z:.2f} m (it needs ε + path tolerance = "
                f"{eps + tol:.2f} m)"
                if gap < 0
                else f"{gap:.3f} m from obstacle `{name}` at {z:.2f} m, closer than ε + path "
                f"tolerance = {eps + tol:.2f} m"
            )
            out.append(
                Diagnostic(
                    "MC222",
                    f"the {what} column of `{d.name}` at station `{station}` (over "
                    f"[{spot[0]:.2f}, {spot[1]:.2f}], {spot[2]:.2f}–{top:.2f} m) passes {where}",
                    span,
                    hint=f"move the drone's pad away from `{name}`"
                    if what == "take-off"
                    else f"move the station away from `{name}`",
                )
            )
    return out


def feasibility(mission: Mission) -> list[Diagnostic]:
    """Every MC221, MC222 and MC223 finding of a checked mission (see the module docstring)."""
    eps = mission.safety.epsilon
    tol = autopilot_margin(mission)
    return _hold_diagnostics(mission, eps, tol) + _column_diagnostics(mission, eps, tol)
