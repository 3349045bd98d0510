"""Power-line generator: towers and shield wires → target hold boxes and obstacles.

Input: a `LineSpec` (towers, wires, spacing, keep-clear distance, hold box, clearance).
Output: a `GeneratedLine` with the targets (one hold box per diverter), the tower and wire
obstacle boxes (inflated by the clearance) and the geometry kept for pictures.

Rules (docs/mission-file.md): the diverters of a span lie on the part of the wire that is at
least `keep_clear` from both towers' footprints, `spacing` apart, centred in that part; their
number is floor(usable / spacing) + 1. A wire hangs as a parabola with `sag` at mid-span.
Boxes are axis-aligned: for a line that is not, each box is the bounding box of the rotated one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from missionc.ir.mission import Box, Obstacle, ObstacleKind, PowerLine, Target, Tower, Vec3, Wire
from missionc.ir.span import NO_SPAN, Span


@dataclass(frozen=True, slots=True)
class WireSpec:
    name: str
    lateral: float = 0.0
    height: float = 0.0
    sag: float = 0.0
    span: Span = NO_SPAN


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
    wire_piece: float = 5.0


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


def _wire_point(a: Vec3, b: Vec3, sag: float, s: float) -> Vec3:
    return (
        a[0] + s * (b[0] - a[0]),
        a[1] + s * (b[1] - a[1]),
        a[2] + s * (b[2] - a[2]) - 4.0 * sag * s * (1.0 - s),
    )


def _rotated_box(
    center: Vec3,
    along: float,
    across: float,
    up: float,
    u: tuple[float, float],
    margin: float = 0.0,
) -> Box:
    hx = abs(u[0]) * along / 2 + abs(u[1]) * across / 2 + margin
    hy = abs(u[1]) * along / 2 + abs(u[0]) * across / 2 + margin
    hz = up / 2 + margin
    return Box(
        (center[0] - hx, center[1] - hy, center[2] - hz),
        (center[0] + hx, center[1] + hy, center[2] + hz),
    )


def _r(v: float) -> float:
    """Round generated coordinates to micrometres so the IR's bytes are platform-stable."""
    return round(v, 6) + 0.0


def _rbox(b: Box) -> Box:
    return Box((_r(b.lo[0]), _r(b.lo[1]), _r(b.lo[2])), (_r(b.hi[0]), _r(b.hi[1]), _r(b.hi[2])))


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


def _tower_obstacles(spec: LineSpec, spans: list[SpanGeometry]) -> list[Obstacle]:
    """Each tower's box, turned along the line (the mean of its spans' directions)."""
    obstacles: list[Obstacle] = []
    for i, t in enumerate(spec.towers):
        dirs = [s.direction for s in spans if i in (s.a, s.b)]
        ux = sum(d[0] for d in dirs)
        uy = sum(d[1] for d in dirs)
        norm = math.hypot(ux, uy) or 1.0
        u = (ux / norm, uy / norm)
        center = (t.base[0], t.base[1], t.base[2] + t.height / 2)
        box = _rotated_box(center, t.footprint[0], t.footprint[1], t.height, u, spec.clearance)
        box = Box((box.lo[0], box.lo[1], max(t.base[2], box.lo[2])), box.hi)
        obstacles.append(Obstacle(t.name, _rbox(box), ObstacleKind.TOWER, t.span))
    return obstacles


def _n_pieces(spec: LineSpec, sg: SpanGeometry) -> int:
    """How many boxes approximate one wire of span `sg`."""
    return max(1, math.ceil(sg.length / min(spec.wire_piece, spec.spacing)))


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
    """The number of targets, obstacles and wire points of the line, from the spans'
    lengths, the spacing and the wire piece, without generating anything."""
    spans = _spans(spec)
    wires = len(spec.wires)
    return LineSizes(
        targets=wires * sum(sg.n_targets for sg in spans),
        obstacles=len(spec.towers) + wires * sum(_n_pieces(spec, sg) for sg in spans),
        wire_points=wires * sum(_n_points(sg) for sg in spans),
    )


def _wire_obstacles(
    spec: LineSpec, sg: SpanGeometry, w: WireSpec, pa: Vec3, pb: Vec3
) -> list[Obstacle]:
    """Wire obstacles: bounding boxes of pieces of wire, inflated by the clearance."""
    out: list[Obstacle] = []
    n_pieces = _n_pieces(spec, sg)
    for j in range(n_pieces):
        s0, s1 = j / n_pieces, (j + 1) / n_pieces
        ends = [_wire_point(pa, pb, w.sag, s) for s in (s0, s1)]
        if s0 < 0.5 < s1:
            ends.append(_wire_point(pa, pb, w.sag, 0.5))
        lo = tuple(min(p[i] for p in ends) - spec.clearance for i in range(3))
        hi = tuple(max(p[i] for p in ends) + spec.clearance for i in range(3))
        out.append(
            Obstacle(
                f"s{sg.index:02d}_{w.name}_w{j + 1:02d}",
                _rbox(Box((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))),
                ObstacleKind.WIRE,
                w.span,
            )
        )
    return out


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
        wp = _wire_point(pa, pb, w.sag, s)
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
    obstacles = _tower_obstacles(spec, spans)
    targets: list[Target] = []
    wires: list[Wire] = []
    for sg in spans:
        ta, tb = towers[sg.a], towers[sg.b]
        u = sg.direction
        left = (-u[1], u[0])
        for w in spec.wires:
            pa = (
                ta.base[0] + w.lateral * left[0],
                ta.base[1] + w.lateral * left[1],
                ta.base[2] + ta.height + w.height,
            )
            pb = (
                tb.base[0] + w.lateral * left[0],
                tb.base[1] + w.lateral * left[1],
                tb.base[2] + tb.height + w.height,
            )
            n_pts = _n_points(sg)
            pts = tuple(_wire_point(pa, pb, w.sag, i / (n_pts - 1)) for i in range(n_pts))
            wires.append(
                Wire(
                    f"s{sg.index:02d}_{w.name}", tuple((_r(p[0]), _r(p[1]), _r(p[2])) for p in pts)
                )
            )
            obstacles.extend(_wire_obstacles(spec, sg, w, pa, pb))
            if sg.n_targets:
                targets.extend(_span_targets(spec, sg, w, pa, pb, len(targets)))
    return GeneratedLine(
        tuple(targets), tuple(obstacles), PowerLine(towers, tuple(wires)), tuple(spans)
    )
