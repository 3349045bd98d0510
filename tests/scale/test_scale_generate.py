"""`missionc generate line`: deterministic, valid mission files of any size and shape."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import yaml
from hypothesis import example, given, settings
from hypothesis import strategies as st

from missionc.check.mission_file import load_mission_text
from missionc.generate import LineScenario, line_mission

ROOT = Path(__file__).resolve().parents[2]


def test_the_same_seed_gives_the_same_text_and_another_seed_another() -> None:
    a = line_mission(LineScenario(spans=4, drones=3, seed=7))
    assert a.text == line_mission(LineScenario(spans=4, drones=3, seed=7)).text
    assert a.text != line_mission(LineScenario(spans=4, drones=3, seed=8)).text


def test_a_straight_line_keeps_its_heading_and_tower_heights_vary() -> None:
    g = line_mission(LineScenario(spans=6, drones=2, bend=0.0, seed=1))
    towers = yaml.safe_load(g.text)["powerline"]["towers"]
    assert all(t["position"][1] == 0 for t in towers)
    assert len({t["height"] for t in towers}) > 1
    bent = yaml.safe_load(line_mission(LineScenario(spans=6, drones=2, bend=10, seed=1)).text)
    assert any(t["position"][1] != 0 for t in bent["powerline"]["towers"])


def test_stations_stand_on_both_sides_and_drones_are_spread_over_them() -> None:
    g = line_mission(LineScenario(spans=8, drones=5, stations=4, bend=0.0, seed=2))
    data = yaml.safe_load(g.text)
    centres = [(s["min"][1] + s["max"][1]) / 2 for s in data["stations"]]
    assert len(centres) == 4 and min(centres) < 0 < max(centres)
    starts = [d["start"] for d in data["drones"]]
    assert sorted(set(starts)) == ["rs1", "rs2", "rs3", "rs4"]
    mission = load_mission_text(g.text, "generated.yaml")
    assert len(mission.targets) == g.targets
    assert len(mission.drones) == 5


def test_a_forty_span_line_has_about_eleven_hundred_diverters() -> None:
    g = line_mission(LineScenario(spans=40, drones=10, stations=8, seed=0))
    assert 1050 <= g.targets <= 1150
    assert math.isclose(g.length, 12_000, rel_tol=0.05)


@settings(max_examples=25, deadline=None, derandomize=True)
@example(  # towers of about 13 m: too short for the default phase conductors
    spans=1,
    drones=1,
    capacity=1,
    stations=0,
    spacing=5.0,
    length=40.0,
    bend=0.0,
    wires=1,
    height=15.0,
    seed=1,
)
@given(
    spans=st.integers(1, 5),
    drones=st.integers(1, 6),
    capacity=st.integers(1, 8),
    stations=st.integers(0, 4),
    spacing=st.sampled_from([5.0, 8.0, 10.0, 25.0]),
    length=st.floats(40.0, 500.0),
    bend=st.floats(0.0, 45.0),
    wires=st.sampled_from([1, 2]),
    height=st.floats(15.0, 60.0),
    seed=st.integers(0, 10_000),
)
def test_every_scenario_gives_a_valid_mission(
    spans: int,
    drones: int,
    capacity: int,
    stations: int,
    spacing: float,
    length: float,
    bend: float,
    wires: int,
    height: float,
    seed: int,
) -> None:
    sc = LineScenario(
        spans=spans,
        drones=drones,
        capacity=capacity,
        stations=stations,
        spacing=spacing,
        span_length=length,
        bend=bend,
        wires=wires,
        tower_height=height,
        seed=seed,
    )
    g = line_mission(sc)  # checks the text with the loader itself
    mission = load_mission_text(g.text, "generated.yaml")
    assert len(mission.targets) == g.targets
    assert mission.timing.horizon == 60 * g.horizon_min


def test_the_command_writes_a_file_that_missionc_check_accepts(tmp_path: Path) -> None:
    out = tmp_path / "line.yaml"
    cmd = [sys.executable, "-m", "missionc.cli"]
    args = ["generate", "line", "--spans", "3", "--spacing", "10", "--drones", "4"]
    args += ["--capacity", "5", "--stations", "2", "--seed", "11", "-o", str(out)]
    made = subprocess.run([*cmd, *args], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert made.returncode == 0, made.stderr
    assert "diverters" in made.stderr
    checked = subprocess.run(
        [*cmd, "check", str(out)], capture_output=True, text=True, cwd=ROOT, timeout=300
    )
    assert checked.returncode == 0, checked.stderr
    assert "targets" in checked.stdout
    printed = subprocess.run(
        [*cmd, *args[:-2]], capture_output=True, text=True, cwd=ROOT, timeout=300
    )
    assert printed.stdout == out.read_text()
