"""The power-line generator: target counts, placement, obstacles."""

from __future__ import annotations

import math

import pytest

from missionc.check.mission_file import load_mission
from missionc.check.powerline import LineSpec, WireSpec, generate, targets_per_span
from missionc.ir.mission import OrientedBox, Tower
from missionc.ir.solid import solids_overlap


@pytest.mark.parametrize(
    ("length", "foot", "keep", "spacing", "expected"),
    [
        (300, 4, 10, 10, 28),
        (25, 1, 2.5, 2.5, 8),
        (300, 0, 0, 10, 31),
        (30, 4, 14, 10, 0),
        (100, 2, 4, 7, 13),
    ],
)
def test_target_count_follows_from_geometry(
    length: float, foot: float, keep: float, spacing: float, expected: int
) -> None:
    usable = length - foot - 2 * keep
    assert targets_per_span(length, foot, keep, spacing)[1] == expected
    if expected:
        assert (expected - 1) * spacing <= usable + 1e-9 < expected * spacing


def _line(angle: float, spans: int = 2) -> LineSpec:
    towers = tuple(
        Tower(
            f"t{i}", (300 * i * math.cos(angle), 300 * i * math.sin(angle), 0.0), 40.0, (4.0, 4.0)
        )
        for i in range(spans + 1)
    )
    return LineSpec(
        towers,
        (WireSpec("sw", 0.0, 0.0, 3.0), WireSpec("sw2", 4.0, 0.0, 2.0)),
        10.0,
        10.0,
        (1.0, 1.0, 0.8),
        1.5,
        0.0,
        0.5,
        5.0,
    )


@pytest.mark.parametrize("angle", [0.0, 0.3, math.pi / 4, 2.0])
def test_targets_clear_of_obstacles_and_towers(angle: float) -> None:
    line = generate(_line(angle))
    assert len(line.targets) == 2 * 2 * 28
    for t in line.targets:
        hold = OrientedBox.axis_aligned(t.box.lo, t.box.hi)
        assert not any(solids_overlap(hold, o.solid) for o in line.obstacles), t.name
        assert t.wire_point is not None
        # at least keep_clear + half footprint from every tower, horizontally
        for tw in line.powerline.towers:
            d = math.hypot(t.wire_point[0] - tw.base[0], t.wire_point[1] - tw.base[1])
            assert d >= 12.0 - 1e-6
        # the hold box lies above its wire point
        assert t.box.lo[2] > t.wire_point[2]
    names = [t.name for t in line.targets]
    assert len(set(names)) == len(names)
    assert [t.line_index for t in line.targets] == list(range(len(names)))


def test_generated_fixture_targets_inside_workspace() -> None:
    m = load_mission("fixtures/line_1span.yaml")
    assert len(m.targets) == 28
    for t in m.targets:
        assert t.box.inside(m.workspace)
        hold = OrientedBox.axis_aligned(t.box.lo, t.box.hi)
        assert not any(solids_overlap(hold, o.solid) for o in m.obstacles)
    spacing = [m.targets[i + 1].box.center[0] - m.targets[i].box.center[0] for i in range(27)]
    assert all(abs(s - 10.0) < 1e-9 for s in spacing)


def test_wire_obstacles_cover_the_wire() -> None:
    line = generate(_line(0.3, spans=1))
    for wire in line.powerline.wires:
        for p in wire.points[1:-1]:
            assert any(o.solid.contains(p) for o in line.obstacles), p
