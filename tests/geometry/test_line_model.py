"""The power line as it hangs: wire pieces around the parabola, conductors, cross-arms, ground."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from missionc.check.mission_file import load_mission
from missionc.check.powerline import (
    DEFAULT_CONDUCTORS,
    WIRE_FIT,
    LineSpec,
    WireSpec,
    attachment,
    generate,
    tower_axis,
    wire_point,
)
from missionc.ir.mission import ObstacleKind, Tower
from missionc.ir.solid import outside_margin

DATA = Path(__file__).resolve().parent / "data"


def _bent_sloped() -> LineSpec:
    """Two spans with a 30° bend at a taller tower on higher ground, two shield wires and
    the default conductors."""
    t1 = Tower("t1", (0.0, 0.0, 0.0), 35.0, (4.0, 4.0))
    t2 = Tower("t2", (200.0, 0.0, 6.0), 42.0, (4.0, 4.0))
    a = math.radians(30)
    t3 = Tower("t3", (200.0 + 200.0 * math.cos(a), 200.0 * math.sin(a), 15.0), 38.0, (4.0, 4.0))
    conductors = tuple(
        WireSpec(n, lat, -below, 3.5, phase=True) for n, lat, below in DEFAULT_CONDUCTORS
    )
    return LineSpec(
        (t1, t2, t3),
        (WireSpec("swl", 3.0, 0.0, 3.0), WireSpec("swr", -3.0, 0.0, 3.0)),
        25.0,
        10.0,
        (1.0, 1.0, 0.8),
        1.5,
        conductors=conductors,
        floor=0.0,
    )


def _tube_points(pa: tuple[float, ...], pb: tuple[float, ...], sag: float, c: float) -> np.ndarray:
    """Points at distance c from the wire, in every direction across it, along the span."""
    out = []
    chord = np.asarray(pb) - np.asarray(pa)
    for s in np.linspace(0.0, 1.0, 241):
        p = np.asarray(wire_point(pa, pb, sag, float(s)))  # type: ignore[arg-type]
        tangent = chord - np.array([0.0, 0.0, 4.0 * sag * (1.0 - 2.0 * s)])
        tangent /= np.linalg.norm(tangent)
        side = np.cross(tangent, [0.0, 0.0, 1.0])
        side /= np.linalg.norm(side)
        up = np.cross(side, tangent)
        for ang in np.linspace(0, 2 * math.pi, 16, endpoint=False):
            out.append(p + c * 0.999 * (math.cos(ang) * side + math.sin(ang) * up))
    return np.asarray(out)


def test_wire_pieces_hold_the_clearance_tube_of_the_hanging_wire() -> None:
    spec = _bent_sloped()
    line = generate(spec)
    axes = [tower_axis(list(line.spans), i) for i in range(3)]
    for sg in line.spans:
        for w in spec.wires + spec.conductors:
            pa = attachment(spec.towers[sg.a], axes[sg.a], w)
            pb = attachment(spec.towers[sg.b], axes[sg.b], w)
            c = spec.conductor_clearance if w.phase else spec.clearance
            pieces = [o for o in line.obstacles if o.name.startswith(f"s{sg.index:02d}_{w.name}_w")]
            assert pieces and all(o.shape is not None for o in pieces)
            pts = _tube_points(pa, pb, w.sag, c)
            inside = np.zeros(len(pts), dtype=bool)
            for o in pieces:
                inside |= outside_margin(o.solid, pts) <= 0
            assert inside.all(), (sg.index, w.name)


def test_pieces_are_tight_above_the_wire() -> None:
    # the top face of a piece lies at most WIRE_FIT above clearance over the wire
    spec = _bent_sloped()
    line = generate(spec)
    axes = [tower_axis(list(line.spans), i) for i in range(3)]
    w = spec.wires[0]
    sg = line.spans[0]
    pa = attachment(spec.towers[0], axes[0], w)
    pb = attachment(spec.towers[1], axes[1], w)
    pieces = [o for o in line.obstacles if o.name.startswith("s01_swl_w")]
    for s in np.linspace(0.02, 0.98, 60):
        p = np.asarray(wire_point(pa, pb, w.sag, float(s)))
        above = p + np.array([0.0, 0.0, spec.clearance + WIRE_FIT + 2e-3])
        # clear of every piece of its own wire just above clearance + fit
        assert min(outside_margin(o.solid, above[None, :])[0] for o in pieces) > 0, s
    assert sg.index == 1


def test_a_wire_attaches_at_one_point_of_a_bend_tower() -> None:
    spec = _bent_sloped()
    line = generate(spec)
    first = next(w for w in line.powerline.wires if w.name == "s01_swl")
    second = next(w for w in line.powerline.wires if w.name == "s02_swl")
    assert first.points[-1] == second.points[0]
    # across the bisector of the bend, 3 m to the left of the tower
    t2 = spec.towers[1]
    end = first.points[-1]
    assert math.isclose(math.hypot(end[0] - t2.base[0], end[1] - t2.base[1]), 3.0, abs_tol=1e-5)
    assert math.isclose(end[2], t2.base[2] + t2.height, abs_tol=1e-6)


def test_conductors_crossarms_and_ground_are_obstacles() -> None:
    spec = _bent_sloped()
    line = generate(spec)
    kinds = {o.kind for o in line.obstacles}
    assert {
        ObstacleKind.TOWER,
        ObstacleKind.WIRE,
        ObstacleKind.CONDUCTOR,
        ObstacleKind.CROSSARM,
        ObstacleKind.GROUND,
    } <= kinds
    arms = [o for o in line.obstacles if o.kind is ObstacleKind.CROSSARM]
    # every tower: three conductor arms and two shield-wire arms (±3 m sticks out of 4 m)
    assert len(arms) == 3 * 5
    # no diverter on a conductor, none of the holds inside any obstacle
    assert all("_L" not in t.name for t in line.targets)
    phases = [w for w in line.powerline.wires if w.phase]
    assert len(phases) == 2 * 3
    # ground: both spans have a base above the floor; a drone standing on the line's ground
    # between the towers is inside it, one 1 m above is not
    ground = [o for o in line.obstacles if o.kind is ObstacleKind.GROUND]
    assert len(ground) == 2
    mid = np.asarray([100.0, 0.0, 3.0])
    down, up = np.array([0.0, 0.0, 0.5]), np.array([0.0, 0.0, 1.0])
    assert outside_margin(ground[0].solid, (mid - down)[None, :])[0] < 0
    assert outside_margin(ground[0].solid, (mid + up)[None, :])[0] > 0


def test_flat_ground_at_the_floor_has_no_ground_obstacle() -> None:
    m = load_mission(Path(__file__).resolve().parents[2] / "fixtures" / "line_1span.yaml")
    assert not [o for o in m.obstacles if o.kind is ObstacleKind.GROUND]
    kinds = {o.kind for o in m.obstacles}
    assert ObstacleKind.CONDUCTOR in kinds and ObstacleKind.CROSSARM in kinds


@pytest.mark.parametrize("sag", [0.0, 1.0, 3.0, 8.0])
def test_pieces_follow_the_sag(sag: float) -> None:
    t1 = Tower("t1", (0.0, 0.0, 0.0), 30.0, (4.0, 4.0))
    t2 = Tower("t2", (300.0, 0.0, 0.0), 30.0, (4.0, 4.0))
    spec = LineSpec((t1, t2), (WireSpec("sw", 0.0, 0.0, sag),), 10.0, 10.0, (1, 1, 0.8), 1.5)
    pieces = [o for o in generate(spec).obstacles if o.kind is ObstacleKind.WIRE]
    n = len(pieces)
    assert sag / n**2 <= WIRE_FIT + 1e-12
    assert n == 1 or sag / (n - 1) ** 2 > WIRE_FIT
