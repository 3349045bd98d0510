"""The monolithic big-M MILP of a tiny mission (bench/monolithic_milp.py), the reduced mock-up
files (bench/reduced_mockup.py) and the scaling plot's SVG writer (bench/scale_plot.py)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bench.monolithic_milp import PER_DEFAULT, solve, to_plan, to_trajectory
from bench.reduced_mockup import reduced_mission
from bench.scale_plot import Point, svg
from missionc.check.mission_file import load_mission_text
from missionc.ir.mission import Mission
from missionc.vehicle.primitives import sampling_matrices
from missionc.verify.verifier import check

ROOT = Path(__file__).resolve().parents[2]

# One drone, one target behind a wall it must climb over, a 16 s horizon.
TINY = """\
mission: tiny
origin: {lat: 37.41, lon: -6.002, alt: 20.0}
workspace: {min: [-1, -1, 0], max: [7, 3, 4]}
obstacles:
  - {name: wall, min: [2.5, -1, 0], max: [3.0, 3, 1.5]}
targets:
  - {name: q1, min: [4.0, 0.7, 1.2], max: [4.6, 1.3, 1.8]}
stations:
  - {name: rs1, min: [0, 0, 0], max: [2, 2, 1]}
drones:
  - {name: d1, start: rs1, capacity: 1, max_velocity: [1.5, 1.5, 1.0], max_acceleration: 1.0}
timing: {horizon: 16 s, install: 2 s, refill: 2 s, period: 1 s, sample: 0.05 s}
safety: {separation: 1.0 m, epsilon: 0.01 m}
objective: {kind: makespan}
"""


@pytest.fixture(scope="module")
def tiny() -> Mission:
    return load_mission_text(TINY, "tiny.yaml", "0" * 64)


def _inside(p: np.ndarray, lo: tuple[float, ...], hi: tuple[float, ...]) -> np.ndarray:
    """Inside margin of points p [K, 3] in the box [lo, hi]."""
    return np.minimum(p - np.asarray(lo), np.asarray(hi) - p).min(axis=1)


def test_the_big_m_milp_of_a_tiny_case_holds_its_boxes_at_the_samples(tiny: Mission) -> None:
    r = solve(tiny, time_limit=60.0)
    assert r.status == "Optimal" and r.has_solution
    assert 0.0 < r.rho <= 0.3 + 1e-6  # the target box is 0.6 m wide
    ((drone, target, k),) = r.visits
    assert (drone, target) == ("d1", "q1")
    p, v = r.positions["d1"], r.velocities["d1"]
    n = p.shape[0] - 1
    samples = sampling_matrices(n, PER_DEFAULT, 1.0) @ np.vstack([p, v])  # [n·PER + 1, 3]
    tol = 1e-6
    ws = tiny.workspace
    assert _inside(samples, ws.lo, ws.hi).min() >= r.rho - tol
    wall = tiny.obstacles[0].box
    assert (-_inside(samples, wall.lo, wall.hi)).min() >= r.rho - tol  # outside the wall
    q = tiny.targets[0].box
    held = samples[k * PER_DEFAULT : (k + 2) * PER_DEFAULT + 1]  # T_ins = 2 s
    assert _inside(held, q.lo, q.hi).min() >= r.rho - tol
    home = tiny.stations[0].box
    assert _inside(p[r.finish["d1"] :], home.lo, home.hi).min() >= r.rho - tol
    assert np.abs(v).max(axis=0).tolist() <= [1.5 + tol, 1.5 + tol, 1.0 + tol]
    assert samples[:, 2].max() > wall.hi[2]  # it had to climb over the wall


def test_the_milp_answer_passes_the_project_verifier(tiny: Mission) -> None:
    r = solve(tiny, time_limit=60.0)
    verdict = check(tiny, to_plan(tiny, r), to_trajectory(tiny, r))
    assert verdict.satisfied, [d.message for d in verdict.diagnostics]
    assert 0.0 < verdict.robustness <= r.rho + 1e-6


def test_reduced_mockup_files_are_valid_missions_of_the_asked_size() -> None:
    name, text = reduced_mission(3, 2, 90.0)
    m = load_mission_text(text, f"{name}.yaml", "0" * 64)
    assert (len(m.targets), len(m.drones), m.timing.horizon) == (3, 2, 90.0)
    assert [r.name for r in m.requirements] == ["ceiling"]


POINTS = [
    Point("scale", "assign", 110, 247.3),
    Point("trajectory", "optimise", 8, 1.3),
    Point("trajectory", "optimise", 28, 5.1),
    Point("monolithic", "monolithic MILP", 8, 600.0, complete=False),
]


def test_the_scaling_svg_is_deterministic() -> None:
    a = svg(POINTS)
    assert a == svg(POINTS)
    assert a.startswith(b"<?xml") and b"<dc:date>" not in a
    code = (
        "import sys; from bench.scale_plot import Point, svg; "
        f"sys.stdout.buffer.write(svg({POINTS!r}))"
    )
    other = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, check=True
    ).stdout
    assert other == a  # the same bytes in another process (fixed hash salt, no date)
    assert svg(POINTS[:-1]) != a
