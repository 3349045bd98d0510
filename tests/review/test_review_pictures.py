"""The pictures: the axis along a bending line, and deterministic bytes that follow the plan."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from missionc.review.build_data import Box2, Scene
from missionc.review.pictures.line_axis import line_axis

PICTURES = ("pictures/profile.svg", "pictures/timeline.svg", "pictures/top.svg")


def _tower(x: float, y: float) -> Box2:
    return Box2((x - 0.5, y - 0.5, 0.0), (x + 0.5, y + 0.5, 10.0))


def test_axis_follows_a_bending_line() -> None:
    # an L: east 100 m, then north 50 m; the towers listed out of order
    towers = tuple(
        (f"tw{i}", _tower(x, y))
        for i, (x, y) in enumerate([(100.0, 0.0), (0.0, 0.0), (100.0, 50.0), (50.0, 0.0)])
    )
    axis = line_axis(Scene(None, towers, (), (), (), (), ()))
    assert axis.points.tolist() == [[0.0, 0.0], [50.0, 0.0], [100.0, 0.0], [100.0, 50.0]]
    s = axis.project(np.array([[25.0, -3.0], [100.0, 25.0], [103.0, 50.0], [-10.0, 0.0]]))
    assert np.allclose(s, [25.0, 125.0, 150.0, 0.0])


def test_axis_without_towers_is_the_targets_direction() -> None:
    targets = tuple(
        (n, Box2((x - 0.3, 2.0 * x - 0.3, 5.0), (x + 0.3, 2.0 * x + 0.3, 5.6)))
        for n, x in (("a", 0.0), ("b", 1.0), ("c", 2.0))
    )
    axis = line_axis(Scene(None, (), (), targets, (), (), ()))
    s = axis.project(np.array([[0.0, 0.0], [2.0, 4.0]]))
    assert np.isclose(s[1] - s[0], np.hypot(2.0, 4.0))


def test_pictures_same_bytes_and_follow_the_plan(pair_builds: dict[str, Path]) -> None:
    base, again = pair_builds["base"], pair_builds["rebuild"]
    for rel in PICTURES:
        assert (base / rel).read_bytes() == (again / rel).read_bytes(), rel
        # a comment in the mission file changes no picture
        assert (base / rel).read_bytes() == (pair_builds["comment"] / rel).read_bytes(), rel
    # the separation moves d2's path, not the plan: top view and profile change, not the timeline
    sep = pair_builds["separation"]
    changed = [rel for rel in PICTURES if (base / rel).read_bytes() != (sep / rel).read_bytes()]
    assert changed == ["pictures/profile.svg", "pictures/top.svg"]
