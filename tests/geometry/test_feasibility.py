"""Feasibility at `missionc check`: holds too close, columns through obstacles, out of reach."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from missionc.check.feasibility import ObstacleIndex, hold_room
from missionc.check.mission_file import load_mission, load_mission_text
from missionc.diagnostics import MissionError
from missionc.ir.mission import Box, Mission, Obstacle, ObstacleKind
from missionc.ir.solid import outside_margin
from missionc.vehicle.autopilot_path import autopilot_margin

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"
LINE = (ROOT / "fixtures" / "line_1span.yaml").read_text(encoding="utf-8")


def _errors(text: str) -> list[tuple[str, str, str | None]]:
    try:
        load_mission_text(text, "case.yaml")
    except MissionError as e:
        return [(d.code, d.message, d.hint) for d in e.diagnostics]
    return []


def test_hold_too_close_to_the_wire_is_diagnosed_with_its_numbers() -> None:
    # a 0.3 m thin hold box 0.7 m above the wire: its floor clears the wire's piece (0.5 m
    # clearance), but no point of it is 0.1 m inside and 0.35 m above the piece
    old = "hold: {size: [1.0, 1.0, 0.8], above: 1.5}"
    assert old in LINE
    errs = _errors(LINE.replace(old, "hold: {size: [1.0, 1.0, 0.3], above: 0.7}"))
    assert errs and {c for c, _, _ in errs} == {"MC221"}
    _code, message, hint = errs[0]
    assert re.search(r"leaves at most 0\.0\d\d m of margin", message), message
    assert "obstacle `s01_sw_w" in message and "(wire)" in message
    assert "ε + path tolerance = 0.35 m" in message
    assert hint is not None
    raised = re.fullmatch(r"raise `powerline.hold.above` to ([\d.]+) m \(it is 0.70 m\)", hint)
    assert raised, hint
    # the hint's value leaves room: the same line with it checks
    fixed = f"hold: {{size: [1.0, 1.0, 0.3], above: {raised.group(1)}}}"
    assert _errors(LINE.replace(old, fixed)) == []
    assert float(raised.group(1)) <= 0.9


def _legacy_boxes(m: Mission) -> list[Obstacle]:
    """The model this replaced: the axis-aligned box of every 5 m chord of the shield wire,
    grown by the clearance, and the towers."""
    assert m.powerline is not None
    out = [o for o in m.obstacles if o.kind is ObstacleKind.TOWER]
    for w in m.powerline.wires:
        if w.phase:
            continue
        for a, b in zip(w.points[:-1], w.points[1:], strict=True):
            lo = tuple(min(a[i], b[i]) - 0.5 for i in range(3))
            hi = tuple(max(a[i], b[i]) + 0.5 for i in range(3))
            out.append(Obstacle("old", Box((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))))
    return out


def test_sloped_span_had_no_room_with_the_old_boxes() -> None:
    m = load_mission(DATA / "sloped_span.yaml")
    tol = autopilot_margin(m)
    eps = m.safety.epsilon
    old = ObstacleIndex(_legacy_boxes(m))
    new = ObstacleIndex(m.obstacles)
    old_rooms = [hold_room(t.box, m.workspace, old, tol).high for t in m.targets]
    new_rooms = [hold_room(t.box, m.workspace, new, tol).low for t in m.targets]
    assert min(old_rooms) < eps  # some hold had no room (and the old boxes cut into it)
    assert min(new_rooms) > 0.39  # every hold has the room of its box: 0.4 m, half its height


@pytest.mark.parametrize("seed", range(5))
def test_hold_room_bounds_the_best_margin(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m = load_mission(DATA / "bent_two_wire.yaml")
    tol = autopilot_margin(m)
    t = m.targets[int(rng.integers(len(m.targets)))]
    # lower the box into the wire's clearance so the obstacles limit it
    dz = -float(rng.uniform(0.3, 0.9))
    box = Box(
        (t.box.lo[0], t.box.lo[1], t.box.lo[2] + dz), (t.box.hi[0], t.box.hi[1], t.box.hi[2] + dz)
    )
    room = hold_room(box, m.workspace, ObstacleIndex(m.obstacles), tol)
    g = np.linspace(0.0, 1.0, 21)
    pts = (
        np.stack(
            np.meshgrid(*(box.lo[i] + g * (box.hi[i] - box.lo[i]) for i in range(3)), indexing="ij")
        )
        .reshape(3, -1)
        .T
    )
    lo, hi = np.asarray(box.lo), np.asarray(box.hi)
    f = np.minimum(pts - lo, hi - pts).min(axis=1)
    for o in m.obstacles:
        f = np.minimum(f, outside_margin(o.solid, pts) - tol)
    assert room.low <= room.high
    assert f.max() <= room.high + 1e-9  # no point beats the upper bound
    assert room.low >= f.max() - 0.05  # and the lower bound is found, to the grid's step


def test_column_through_a_conductor_span_is_diagnosed() -> None:
    # a station right under the line, its pad under the conductors' clearance
    text = LINE.replace(
        "  - {name: rs2, min: [218, -46, 0], max: [230, -34, 2]}",
        "  - {name: rs2, min: [218, -46, 0], max: [230, -34, 2]}\n"
        "  - {name: rs3, min: [140, -2, 20], max: [146, 4, 22]}",
    ).replace(
        "  - {name: d3, start: rs2,",
        "  - {name: d4, start: rs3, capacity: 5, max_velocity: [3, 3, 2], max_acceleration: 2}\n"
        "  - {name: d3, start: rs2,",
    )
    errs = _errors(text)
    codes = {c for c, _, _ in errs}
    assert "MC222" in codes, errs
    msgs = [m for c, m, _ in errs if c == "MC222"]
    assert any("take-off column of `d4` at station `rs3`" in m and "`s01_L" in m for m in msgs)
    assert any("landing column of `d1` at station `rs3`" in m for m in msgs)


def test_hold_under_the_ceiling_is_out_of_reach() -> None:
    # 0.3 m thin hold boxes, the workspace's ceiling 2 cm over the highest one: inside the
    # workspace, but no point of that box keeps ε inside it and ε + tol under the ceiling
    old = "hold: {size: [1.0, 1.0, 0.8], above: 1.5}"
    thin = LINE.replace(old, "hold: {size: [1.0, 1.0, 0.3], above: 1.5}")
    top = max(t.box.hi[2] for t in load_mission_text(thin, "thin.yaml").targets)
    ceiling = f"max: [320, 20, {top + 0.02:.3f}]"
    errs = _errors(thin.replace("max: [320, 20, 60]", ceiling))
    assert errs and {c for c, _, _ in errs} == {"MC223"}, errs
    assert "within its limits" in errs[0][1] and "workspace" in errs[0][1]
