"""Faces of the obstacle terms: a path that enters a box must not get opposite faces in a row."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from missionc.assign import assign
from missionc.check.mission_file import load_mission
from missionc.ir.solid import OrientedBox, face_margins
from missionc.trajectory import optimise
from missionc.trajectory.terms import choose_faces
from missionc.verify import require_verified

DATA = Path(__file__).resolve().parent / "data"

BOX = OrientedBox.axis_aligned((0.0, 0.0, 0.0), (2.0, 2.0, 1.0))


def _rising_through() -> np.ndarray:
    """A path that rises through the box from below (x = y = 1), then holds above it."""
    z = np.linspace(-1.0, 2.0, 31)
    return np.stack([np.ones_like(z), np.ones_like(z), z], axis=1)


def _around() -> np.ndarray:
    """A path on the same samples that stays beside the box (y > 2), above its top at the end."""
    z = np.linspace(-1.0, 2.0, 31)
    y = np.where(z < 1.5, 3.0, 3.0 - (z - 1.5))
    return np.stack([np.ones_like(z), y, z], axis=1)


def test_penetrating_run_alone_switches_below_to_above() -> None:
    # without a reference the best face of each sample: below (4), then above (5)
    faces = choose_faces(face_margins(BOX, _rising_through()), np.ones(31, dtype=bool))
    assert set(faces.tolist()) == {4, 5}


def test_penetrating_run_takes_the_reference_faces() -> None:
    p, ref = _rising_through(), _around()
    mask = np.ones(31, dtype=bool)
    faces = choose_faces(face_margins(BOX, p), mask, face_margins(BOX, ref))
    assert (faces == 3).all()  # beside the box (y ≥ hi): the reference clears it all along
    # every chosen face is one the reference path satisfies
    assert (face_margins(BOX, ref)[np.arange(31), faces] > 0).all()


def test_clear_run_keeps_its_own_face() -> None:
    p = _around()
    mask = np.ones(31, dtype=bool)
    faces = choose_faces(face_margins(BOX, p), mask, face_margins(BOX, _rising_through()))
    assert (faces == 3).all()


def test_diagonal_span_hold_above_wire_boxes_builds() -> None:
    # holds right above the bounding boxes of a diagonal span's wire pieces: the first NLP's
    # solution climbs through a wire box the guess kept away from; its refinement terms must
    # not ask for "below, then above" (ρ was −0.73 m, MC404)
    m = load_mission(DATA / "diagonal_hold.yaml")
    plan = assign(m)
    v = require_verified(m, plan, optimise(m, plan))
    assert v.satisfied and v.robustness >= m.safety.epsilon
