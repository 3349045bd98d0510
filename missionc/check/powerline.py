"""Power-line generator: towers, shield wires and phase conductors → hold boxes and obstacles.

Input: a `LineSpec` (towers, shield wires, phase conductors, spacing, keep-clear distance,
hold box, clearances). Output: a `GeneratedLine` with the targets (one hold box per diverter
on a shield wire), the obstacles and the geometry kept for pictures.

Rules (docs/mission-file.md):
- The diverters of a span lie on the part of each shield wire at least `keep_clear` from
  both towers' footprints, `spacing` apart, centred in that part; their number is
  floor(usable / spacing) + 1. Phase conductors carry none.
- Every wire hangs as a parabola with `sag` at mid-span below the chord between its
  attachments. At each tower a wire attaches `lateral` metres across the tower's own axis
  (the bisector of its spans, as its cross-arms are), at its height relative to the top.
- Obstacles are boxes turned in their own frame (`missionc.ir.solid.OrientedBox`), so a
  bend or a slope costs nothing: each wire is a chain of pieces, each the box around its
  chord in the chord's own frame (along the chord, level across it, perpendicular above),
  grown by the wire's clearance (`clearance` for shield wires, `conductor_clearance` for
  conductors) and, below the chord only, by the most the parabola hangs under the chord
  over the piece; pieces are at most `wire_piece` long and short enough that the parabola
  stays within `WIRE_FIT` of their chords. Towers are boxes along their own axis from the
  ground to the top; every wire attached off the tower's body has a cross-arm (with the
  insulator string of a conductor below it). Where the ground under a span (the straight
  line between its towers' bases) stands above the workspace's floor, a ground obstacle
  fills the corridor under the wires down to that floor.
Every obstacle also carries its axis-aligned bounding box for what only needs an outline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from missionc.ir.mission import (
    Box,
    Obstacle,
    ObstacleKind,
    OrientedBox,
    PowerLine,
    Target,
    Tower,
    Vec3,
    Wire,
)
from missionc.ir.span import NO_SPAN, Span

WIRE_FIT = 0.02
"""m: the most a wire may hang below the chord of the piece that bounds it."""
ARM_DEPTH = 1.0
"""m: depth of a lattice cross-arm (its height)."""
ARM_WIDTH = 1.0
"""m: width of a cross-arm along the line."""
ARM_OVERHANG = 0.5
"""m: how far a cross-arm reaches beyond the attachment it carries."""
DEFAULT_CONDUCTORS: tuple[tuple[str, float, float], ...] = (
    ("L1", 4.0, 7.0),
    ("L2", -4.0, 10.0),
    ("L3", 4.0, 13.0),
)
"""(name, lateral, metres below the tower top) of the phase conductors of a common
single-circuit lattice tower: three staggered cross-arms, alternately left and right, 3 m
apart, the first 7 m below the top (the shield wire on the peak shields them within 30°)."""
PAD = 1e-5
"""m: solids are grown by this before rounding, so rounded numbers still bound the wire."""


@dataclass(frozen=True, slots=True)
class WireSpec:
    """A wire: `height` relative to the tower top (up positive), `lateral` across the line
    (left positive), `sag` at mid-span; a phase conductor when `phase`."""

    name: str
    lateral: float = 0.0
    height: float = 0.0
    sag: float = 0.0
    span: Span = NO_SPAN
    phase: bool = False


@dataclass(frozen=True, slots=True)
class LineSpec:
    towers: tuple[Tower, ...]
    wires: tuple[WireSpec, ...]
    spacing: float
    keep_clear: float
    hold_size: Vec3
    hold_above: float
    hold_lateral: float = 0.0
    clearance: float = 0.5
    wire_piece: float | None = None
    """Longest wire piece, m (None: as long as `WIRE_FIT` allows)."""
    conductors: tuple[WireSpec, ...] = ()
    conductor_clearance: float = 4.6
    insulator: float = 1.5
    """m: the insulator string from a conductor's cross-arm down to the conductor."""
    floor: float = 0.0
    """The workspace's floor: ground obstacles only where the ground stands above it."""


@dataclass(frozen=True, slots=True)
class SpanGeometry:
    """One span between towers `a` and `b` (indices), with its horizontal direction."""

    index: int
    a: int
    b: int
    length: float
    direction: tuple[float, float]
    usable: float
    n_targets: int


@dataclass(frozen=True, slots=True)
class GeneratedLine:
    targets: tuple[Target, ...]
    obstacles: tuple[Obstacle, ...]
    powerline: PowerLine
    spans: tuple[SpanGeometry, ...]


def targets_per_span(
    length: float, footprint_along: float, keep_clear: float, spacing: float
) -> tuple[float, int]:
    """(usable length, number of diverters) of a span of horizontal `length`."""
    usable = length - footprint_along - 2.0 * keep_clear
    if usable < -1e-9:
        return usable, 0
    return usable, math.floor(max(usable, 0.0) / spacing + 1e-9) + 1


def wire_point(a: Vec3, b: Vec3, sag: float, s: float) -> Vec3:
    """The point at fraction `s` of a wire hanging from `a` to `b` (parabola, `sag` at
    mid-span below the chord)."""
    return (
        a[0] + s * (b[0] - a[0]),
        a[1] + s * (b[1] - a[1]),
        a[2] + s * (b[2] - a[2]) - 4.0 * sag * s * (1.0 - s),
    )


def _r(v: float) -> float:
    """Round generated coordinates to micrometres so the IR's bytes are platform-stable."""
    return round(v, 6) + 0.0


def _rbox(b: Box) -> Box:
    return Box((_r(b.lo[0]), _r(b.lo[1]), _r(b.lo[2])), (_r(b.hi[0]), _r(b.hi[1]), _r(b.hi[2])))


def _rotated_box(
    center: Vec3, along: float, across: float, up: float, u: tuple[float, float]
) -> Box:
    """The axis-aligned bounding box of a box [along, across, up] turned to heading u."""
    hx = abs(u[0]) * along / 2 + abs(u[1]) * across / 2
    hy = abs(u[1]) * along / 2 + abs(u[0]) * across / 2
    hz = up / 2
    return Box(
        (center[0] - hx, center[1] - hy, center[2] - hz),
        (center[0] + hx, center[1] + hy, center[2] + hz),
    )


def _frame(e1: Vec3) -> tuple[Vec3, Vec3, Vec3]:
    """Axes of a frame whose first axis is the (non-vertical) direction e1: the second level
    and to its left, the third perpendicular to both, pointing up."""
    n = math.hypot(e1[0], e1[1])
    e2 = (-e1[1] / n, e1[0] / n, 0.0)
    e3 = (
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    )
    return e1, e2, e3


def _dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _down(v: Vec3, pad: float = 0.0) -> Vec3:
    """Rounded down to micrometres after subtracting `pad`."""
    x, y, z = (math.floor((c - pad) * 1e6) / 1e6 + 0.0 for c in v)
    return (x, y, z)


def _up(v: Vec3, pad: float = 0.0) -> Vec3:
    """Rounded up to micrometres after adding `pad`."""
    x, y, z = (math.ceil((c + pad) * 1e6) / 1e6 + 0.0 for c in v)
    return (x, y, z)


def _unit(a: Vec3) -> Vec3:
    x, y, z = (round(c, 9) + 0.0 for c in a)
    return (x, y, z)


def _solid(axes: tuple[Vec3, Vec3, Vec3], lo: Vec3, hi: Vec3) -> OrientedBox:
    """An oriented box with axes rounded to 1e-9 and extents rounded outwards to
    micrometres (after growing by `PAD`), so the rounded solid still holds the exact one."""
    return OrientedBox(
        (_unit(axes[0]), _unit(axes[1]), _unit(axes[2])), _down(lo, PAD), _up(hi, PAD)
    )


def _obstacle(name: str, solid: OrientedBox, kind: ObstacleKind, span: Span) -> Obstacle:
    """An obstacle of a solid, with its bounding box rounded outwards to micrometres."""
    lo, hi = solid.bounds()
    return Obstacle(name, Box(_down(lo), _up(hi)), kind, span, solid)


def _spans(spec: LineSpec) -> list[SpanGeometry]:
    """The span between each pair of consecutive towers and how many diverters fit it."""
    towers = spec.towers
    spans: list[SpanGeometry] = []
    for k in range(len(towers) - 1):
        a, b = towers[k], towers[k + 1]
        dx, dy = b.base[0] - a.base[0], b.base[1] - a.base[1]
        length = math.hypot(dx, dy)
        u = (dx / length, dy / length) if length > 0 else (1.0, 0.0)
        along = max(a.footprint[0], b.footprint[0])
        usable, n = targets_per_span(length, along, spec.keep_clear, spec.spacing)
        spans.append(SpanGeometry(k + 1, k, k + 1, length, u, usable, n))
    return spans


def tower_axis(spans: list[SpanGeometry], i: int) -> tuple[float, float]:
    """Tower i's horizontal axis along the line: the mean of its spans' directions."""
    dirs = [s.direction for s in spans if i in (s.a, s.b)]
    ux = sum(d[0] for d in dirs)
    uy = sum(d[1] for d in dirs)
    norm = math.hypot(ux, uy) or 1.0
    return (ux / norm, uy / norm)


def attachment(tower: Tower, u: tuple[float, float], w: WireSpec) -> Vec3:
    """Where wire `w` attaches to a tower whose axis along the line is u."""
    return (
        tower.base[0] - w.lateral * u[1],
        tower.base[1] + w.lateral * u[0],
        tower.base[2] + tower.height + w.height,
    )


def _local(axes: tuple[Vec3, Vec3, Vec3], p: Vec3) -> Vec3:
    """p in the coordinates of a frame (its axes are the rows)."""
    return (_dot(axes[0], p), _dot(axes[1], p), _dot(axes[2], p))


def _local_range(axes: tuple[Vec3, Vec3, Vec3], pts: list[Vec3]) -> tuple[Vec3, Vec3]:
    qs = [_local(axes, p) for p in pts]
    lo = [min(q[i] for q in qs) for i in range(3)]
    hi = [max(q[i] for q in qs) for i in range(3)]
    return (lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])


def _tower_obstacles(spec: LineSpec, axes: list[tuple[float, float]]) -> list[Obstacle]:
    """Each tower's box along its own axis, from the ground to the top, plus clearance."""
    out: list[Obstacle] = []
    c = spec.clearance
    for t, u in zip(spec.towers, axes, strict=True):
        frame = ((u[0], u[1], 0.0), (-u[1], u[0], 0.0), (0.0, 0.0, 1.0))
        q = _local(frame, t.base)
        fa, fc = t.footprint[0] / 2 + c, t.footprint[1] / 2 + c
        lo = (q[0] - fa, q[1] - fc, q[2])
        hi = (q[0] + fa, q[1] + fc, q[2] + t.height + c)
        out.append(_obstacle(t.name, _solid(frame, lo, hi), ObstacleKind.TOWER, t.span))
    return out


def _arm_obstacles(
    spec: LineSpec, axes: list[tuple[float, float]], wires: tuple[WireSpec, ...]
) -> list[Obstacle]:
    """A cross-arm for every wire attached off its tower's body: across from the tower's
    axis to `ARM_OVERHANG` beyond the attachment, `ARM_WIDTH` along the line, `ARM_DEPTH`
    deep (above the insulator string of a conductor, which it covers down to the
    conductor; under a shield wire), plus the clearance."""
    out: list[Obstacle] = []
    c = spec.clearance
    for t, u in zip(spec.towers, axes, strict=True):
        frame = ((u[0], u[1], 0.0), (-u[1], u[0], 0.0), (0.0, 0.0, 1.0))
        for w in wires:
            if abs(w.lateral) <= t.footprint[1] / 2:
                continue
            p = attachment(t, u, w)
            q = _local(frame, p)
            q_axis = _dot(frame[1], t.base)
            below = 0.0 if w.phase else ARM_DEPTH
            above = spec.insulator + ARM_DEPTH if w.phase else 0.0
            lo = (
                q[0] - ARM_WIDTH / 2 - c,
                min(q_axis, q[1]) - ARM_OVERHANG - c,
                q[2] - below - c,
            )
            hi = (
                q[0] + ARM_WIDTH / 2 + c,
                max(q_axis, q[1]) + ARM_OVERHANG + c,
                q[2] + above + c,
            )
            solid = _solid(frame, lo, hi)
            out.append(_obstacle(f"{t.name}_{w.name}_arm", solid, ObstacleKind.CROSSARM, w.span))
    return out


def _pieces(spec: LineSpec, length: float, sag: float) -> int:
    """How many pieces a wire of a span of chord `length` is cut into (see the module
    docstring): the parabola hangs at most sag·(1/n)² below a piece's chord."""
    n = math.ceil(math.sqrt(sag / WIRE_FIT)) if sag > 0 else 1
    if spec.wire_piece is not None and spec.wire_piece > 0:
        n = max(n, math.ceil(length / spec.wire_piece))
    return max(1, n)


def _n_points(sg: SpanGeometry) -> int:
    """How many points draw one wire of span `sg` (one every 5 m)."""
    return max(2, math.ceil(sg.length / 5.0) + 1)


@dataclass(frozen=True, slots=True)
class LineSizes:
    """How many objects `generate(spec)` makes, known before it makes them."""

    targets: int
    obstacles: int
    wire_points: int


def sizes(spec: LineSpec) -> LineSizes:
    """The number of targets, obstacles and wire points of the line, from the spans, the
    wires' attachments and sags, without generating anything."""
    spans = _spans(spec)
    axes = [tower_axis(spans, i) for i in range(len(spec.towers))]
    every = spec.wires + spec.conductors
    arms = sum(1 for t in spec.towers for w in every if abs(w.lateral) > t.footprint[1] / 2)
    pieces = 0
    for sg in spans:
        ta, tb = spec.towers[sg.a], spec.towers[sg.b]
        for w in every:
            pa, pb = attachment(ta, axes[sg.a], w), attachment(tb, axes[sg.b], w)
            pieces += _pieces(spec, math.dist(pa, pb), w.sag)
    return LineSizes(
        targets=len(spec.wires) * sum(sg.n_targets for sg in spans),
        obstacles=len(spec.towers) + arms + pieces + sum(_has_ground(spec, sg) for sg in spans),
        wire_points=len(every) * sum(_n_points(sg) for sg in spans),
    )


def _wire_obstacles(
    spec: LineSpec, sg: SpanGeometry, w: WireSpec, pa: Vec3, pb: Vec3
) -> list[Obstacle]:
    """Wire obstacles: the box of each piece in its chord's own frame, grown by the
    clearance and below the chord by the most the parabola hangs under it."""
    out: list[Obstacle] = []
    c = spec.conductor_clearance if w.phase else spec.clearance
    kind = ObstacleKind.CONDUCTOR if w.phase else ObstacleKind.WIRE
    n = _pieces(spec, math.dist(pa, pb), w.sag)
    bulge = w.sag / (n * n)
    for j in range(n):
        p0 = wire_point(pa, pb, w.sag, j / n)
        p1 = wire_point(pa, pb, w.sag, (j + 1) / n)
        d = (p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2])
        norm = math.sqrt(_dot(d, d))
        axes = _frame((d[0] / norm, d[1] / norm, d[2] / norm))
        lo, hi = _local_range(axes, [p0, p1])
        # the parabola below the chord: −b·ẑ, in the piece's axes (−b·z1, 0, −b·z3)
        z1, z3 = axes[0][2], axes[2][2]
        lo = (lo[0] - c - bulge * abs(z1), lo[1] - c, lo[2] - c - bulge * z3)
        hi = (hi[0] + c + bulge * abs(z1), hi[1] + c, hi[2] + c)
        solid = _solid(axes, lo, hi)
        out.append(_obstacle(f"s{sg.index:02d}_{w.name}_w{j + 1:02d}", solid, kind, w.span))
    return out


def _has_ground(spec: LineSpec, sg: SpanGeometry) -> bool:
    """Whether the ground under span `sg` stands above the workspace's floor."""
    return max(spec.towers[sg.a].base[2], spec.towers[sg.b].base[2]) > spec.floor


def _ground_obstacle(
    spec: LineSpec, sg: SpanGeometry, wires: tuple[WireSpec, ...]
) -> Obstacle | None:
    """The ground under a span where it stands above the workspace's floor: a slab whose
    top is the straight line between the towers' bases (level across the line), across
    the corridor under the wires, down below the floor; None where the floor covers it."""
    if not _has_ground(spec, sg):
        return None
    ta, tb = spec.towers[sg.a], spec.towers[sg.b]
    top = max(ta.base[2], tb.base[2])
    d = (tb.base[0] - ta.base[0], tb.base[1] - ta.base[1], tb.base[2] - ta.base[2])
    norm = math.sqrt(_dot(d, d))
    axes = _frame((d[0] / norm, d[1] / norm, d[2] / norm))
    lo, hi = _local_range(axes, [ta.base, tb.base])
    corridor = max(
        abs(w.lateral) + (spec.conductor_clearance if w.phase else spec.clearance) for w in wires
    )
    corridor = max(corridor, ta.footprint[1] / 2, tb.footprint[1] / 2)
    depth = top - spec.floor + 1.0
    lo = (lo[0], lo[1] - corridor, hi[2] - depth)
    hi = (hi[0], hi[1] + corridor, hi[2])
    return _obstacle(f"s{sg.index:02d}_ground", _solid(axes, lo, hi), ObstacleKind.GROUND, tb.span)


def _span_targets(
    spec: LineSpec, sg: SpanGeometry, w: WireSpec, pa: Vec3, pb: Vec3, first_index: int
) -> list[Target]:
    """The hold boxes of the diverters on one wire of one span, evenly spaced and centred
    between the keep-clear zones; `first_index` is the first one's rank along the line."""
    ta, tb = spec.towers[sg.a], spec.towers[sg.b]
    u = sg.direction
    left = (-u[1], u[0])
    along = max(ta.footprint[0], tb.footprint[0])
    d0 = along / 2 + spec.keep_clear
    first = d0 + (sg.usable - (sg.n_targets - 1) * spec.spacing) / 2
    out: list[Target] = []
    for j in range(sg.n_targets):
        s = (first + j * spec.spacing) / sg.length
        wp = wire_point(pa, pb, w.sag, s)
        c = (
            wp[0] + spec.hold_lateral * left[0],
            wp[1] + spec.hold_lateral * left[1],
            wp[2] + spec.hold_above,
        )
        box = _rotated_box(c, spec.hold_size[0], spec.hold_size[1], spec.hold_size[2], u)
        out.append(
            Target(
                f"s{sg.index:02d}_{w.name}_{j + 1:02d}",
                _rbox(box),
                w.span,
                (_r(wp[0]), _r(wp[1]), _r(wp[2])),
                first_index + j,
            )
        )
    return out


def generate(spec: LineSpec) -> GeneratedLine:
    """Generate targets and obstacles of a power line (see the module docstring)."""
    towers = spec.towers
    spans = _spans(spec)
    axes = [tower_axis(spans, i) for i in range(len(towers))]
    every = spec.wires + spec.conductors
    obstacles = _tower_obstacles(spec, axes) + _arm_obstacles(spec, axes, every)
    targets: list[Target] = []
    wires: list[Wire] = []
    for sg in spans:
        ta, tb = towers[sg.a], towers[sg.b]
        for w in every:
            pa, pb = attachment(ta, axes[sg.a], w), attachment(tb, axes[sg.b], w)
            n_pts = _n_points(sg)
            pts = tuple(wire_point(pa, pb, w.sag, i / (n_pts - 1)) for i in range(n_pts))
            wires.append(
                Wire(
                    f"s{sg.index:02d}_{w.name}",
                    tuple((_r(p[0]), _r(p[1]), _r(p[2])) for p in pts),
                    w.phase,
                )
            )
            obstacles.extend(_wire_obstacles(spec, sg, w, pa, pb))
            if sg.n_targets and not w.phase:
                targets.extend(_span_targets(spec, sg, w, pa, pb, len(targets)))
        ground = _ground_obstacle(spec, sg, every)
        if ground is not None:
            obstacles.append(ground)
    return GeneratedLine(
        tuple(targets), tuple(obstacles), PowerLine(towers, tuple(wires)), tuple(spans)
    )
