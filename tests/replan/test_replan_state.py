"""The saved state of a build (state/plan.json, state/trajectory.json): exact round trip,
MC606 for files that are malformed, tampered with or of another mission or whose hash the
manifest does not record, and the same replan from a build and from `missionc replan`."""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import shutil
from pathlib import Path
from typing import Any

import pytest
from replan_cases import built

from missionc import __version__, api
from missionc.diagnostics import MissionError
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import SolverReport, Trajectory
from missionc.replan import parse_event, replan_files, replan_folder
from missionc.replan.build_folder import load_build, read_build
from missionc.review.views import review_files
from missionc.statefiles.read import plan_from_data, trajectory_from_data
from missionc.statefiles.write import (
    STATE_PLAN,
    STATE_TRAJECTORY,
    exact_json,
    plan_data,
    plan_state,
    trajectory_data,
    trajectory_state,
)

ROOT = Path(__file__).resolve().parents[2]


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def _round_trip(m: Mission, p: Plan, tr: Trajectory) -> tuple[Plan, Trajectory]:
    p2 = plan_from_data(json.loads(plan_state(p)), m)
    tr2 = trajectory_from_data(json.loads(trajectory_state(tr)), m, p)
    return p2, tr2


@pytest.fixture(scope="module")
def mockup_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The mock-up built as a user would (relative path: its spans differ from those of the
    mission `load_build` reloads from the copy in the folder's source/)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(ROOT)
        return api.build(Path("fixtures/paper_mockup.yaml"), tmp_path_factory.mktemp("b")).folder


def test_round_trip_is_exact_on_the_mockup() -> None:
    m, p, tr = built()
    p2, tr2 = _round_trip(m, p, tr)
    assert p2 == p and tr2 == tr
    assert plan_state(p2) == plan_state(p) and trajectory_state(tr2) == trajectory_state(tr)
    # the canonical IR dump rounds: it would not give the same trajectory back
    floats = [x for d in tr.drones for pos in d.positions for x in pos]
    assert any(round(x, 6) != x for x in floats)


def test_round_trip_is_exact_on_line_1span() -> None:
    from missionc.assign import assign
    from missionc.check.mission_file import load_mission
    from missionc.trajectory import optimise

    m = load_mission(ROOT / "fixtures" / "line_1span.yaml")
    p = assign(m)
    tr = optimise(m, p)
    p2, tr2 = _round_trip(m, p, tr)
    assert p2 == p and tr2 == tr


def test_exact_json_keeps_every_bit_and_special_values() -> None:
    xs = [0.1, 1 / 3, -0.0, 5e-324, 1.7976931348623157e308, 123456789.123456789, 2.0]
    assert [float(x) for x in json.loads(exact_json(xs))] == xs
    assert exact_json({"b": [1, 2.5], "a": {"c": True}}) == (
        b'{\n  "a": {\n    "c": true\n  },\n  "b": [1, 2.5]\n}\n'
    )
    m, p, tr = built()
    odd = dataclasses.replace(p, bound=float("-inf"), gap=float("inf"))
    assert plan_from_data(json.loads(plan_state(odd)), m) == odd
    rep = dataclasses.replace(tr, reports=(SolverReport("x", "failed", False, 3, float("inf")),))
    assert trajectory_from_data(json.loads(trajectory_state(rep)), m) == rep
    with pytest.raises(ValueError):
        exact_json([float("nan")])


def test_the_build_writes_the_state_and_the_manifest_records_it(mockup_build: Path) -> None:
    manifest = json.loads((mockup_build / "manifest.json").read_bytes())
    for rel in (STATE_PLAN, STATE_TRAJECTORY):
        data = (mockup_build / rel).read_bytes()
        assert manifest["artefacts"][rel] == hashlib.sha256(data).hexdigest()
    b = read_build(mockup_build)
    _, p, tr = built()  # the same mission solved in this process
    assert b.plan == p and b.trajectory == tr


def _broken(mission: Mission, data: dict[str, Any], kind: str) -> str:
    with pytest.raises(MissionError) as err:
        if kind == "plan":
            plan_from_data(data, mission)
        else:
            trajectory_from_data(data, mission)
    d = err.value.diagnostics[0]
    assert d.code == "MC606" and d.hint
    return d.message


def test_mc606_for_state_of_the_wrong_shape_or_of_another_mission() -> None:
    m, p, tr = built()
    good_p, good_t = plan_data(p), trajectory_data(tr)

    def plan_with(**change: Any) -> dict[str, Any]:
        return {**json.loads(exact_json(good_p)), **change}

    def traj_with(**change: Any) -> dict[str, Any]:
        return {**json.loads(exact_json(good_t)), **change}

    assert "malformed at the top level" in _broken(m, [], "plan")
    assert "malformed at drones" in _broken(m, plan_with(drones=[{"drone": "d1"}]), "plan")
    assert "malformed at objective_kind" in _broken(m, plan_with(objective_kind="x"), "plan")
    assert "not `paper_mockup`" in _broken(m, plan_with(mission="other"), "plan")
    bad = plan_with()
    bad["drones"][0]["drone"] = "d9"
    assert "unknown drone `d9`" in _broken(m, bad, "plan")
    bad = plan_with()
    bad["drones"][0]["sorties"][0]["visits"][0]["target"] = "nowhere"
    assert "unknown target `nowhere`" in _broken(m, bad, "plan")
    bad = plan_with()
    bad["drones"][0]["sorties"][0]["land"] = -1.0
    assert "not a valid plan" in _broken(m, bad, "plan")

    assert "its period is 0.5 s" in _broken(m, traj_with(period=0.5), "trajectory")
    assert "not `paper_mockup`" in _broken(m, traj_with(mission="x"), "trajectory")
    bad = traj_with()
    bad["drones"][0]["positions"].pop()
    bad["drones"][0]["velocities"].pop()
    assert "waypoints" in _broken(m, bad, "trajectory")
    bad = traj_with()
    bad["drones"][0]["velocities"].pop()
    assert "not a valid trajectory" in _broken(m, bad, "trajectory")
    bad = traj_with()
    bad["drones"][1]["positions"][3] = [1.0, 2.0]
    assert "malformed at drones/1/positions/3" in _broken(m, bad, "trajectory")
    bad = traj_with(drones=traj_with()["drones"][:-1])
    assert "no trajectory for drone(s)" in _broken(m, bad, "trajectory")


def test_mc606_for_a_tampered_or_missing_state_file(mockup_build: Path, tmp_path: Path) -> None:
    copy = tmp_path / "paper_mockup"
    shutil.copytree(mockup_build, copy)
    data = json.loads((copy / STATE_PLAN).read_bytes())
    data["drones"][0]["sorties"][0]["land"] += 1.0
    (copy / STATE_PLAN).write_bytes(exact_json(data))
    with pytest.raises(MissionError) as err:
        load_build(copy)
    assert err.value.diagnostics[0].code == "MC606"
    assert "changed since the build" in err.value.diagnostics[0].message
    (copy / STATE_TRAJECTORY).unlink()
    shutil.copy(mockup_build / STATE_PLAN, copy / STATE_PLAN)
    with pytest.raises(MissionError) as err:
        load_build(copy)
    assert "is gone" in err.value.diagnostics[0].message


def test_a_manifest_without_the_state_hashes_is_mc606(mockup_build: Path, tmp_path: Path) -> None:
    """A missing hash is not a reason to trust a file: the state is read only with the
    SHA-256 the manifest records (a folder without them is not replanned from)."""
    copy = tmp_path / "paper_mockup"
    shutil.copytree(mockup_build, copy)
    manifest = json.loads((copy / "manifest.json").read_bytes())
    del manifest["artefacts"][STATE_PLAN]
    (copy / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(MissionError) as err:
        read_build(copy)
    [d] = err.value.diagnostics
    assert d.code == "MC606" and f"records no SHA-256 of {STATE_PLAN}" in d.message


def _messages(mcap: bytes) -> list[tuple[str, int, bytes]]:
    """Every message of an MCAP log but the replan's event notes."""
    from mcap.reader import make_reader

    reader = make_reader(io.BytesIO(mcap))
    return [
        (ch.topic, msg.log_time, msg.data)
        for _, ch, msg in reader.iter_messages(log_time_order=True)
        if b'"name":"replan"' not in msg.data
    ]


def test_build_and_replan_command_give_the_same_replan(mockup_build: Path, tmp_path: Path) -> None:
    """The replan `missionc build` made for the mission file's event d1_lost (from the plan
    in memory) and the ones made from the build folder are the same bytes."""
    built_files = _files(mockup_build / "replan" / "d1_lost")
    m, p, tr = load_build(mockup_build)
    [event] = [e for e in m.events if e.name == "d1_lost"]
    _, files = replan_files(m, p, tr, event, tool_version=__version__)
    files.update(review_files(files))  # the pictures and report every build adds
    assert sorted(files) == sorted(built_files)
    assert [k for k in files if files[k] != built_files[k]] == []
    # the same event typed on the command line, replanned in a copy of the build folder
    copy = tmp_path / "paper_mockup"
    shutil.copytree(mockup_build, copy)
    text = "d1 fails at 48 land_at_station"
    [(folder, _)] = api.replan(copy, [text])
    assert folder == copy / replan_folder(parse_event(text, m))
    cli_files = _files(folder)
    assert sorted(cli_files) == sorted(built_files)
    differ = [k for k in cli_files if cli_files[k] != built_files[k]]
    # both name the event (d1_lost, or one made from the text): replan.json, the MCAP log's
    # event notes, the manifest (which also hashes the two), the report and the timeline
    assert sorted(differ) == [
        "manifest.json",
        "pictures/timeline.svg",
        "replan.json",
        "report.html",
        "trajectory.mcap",
    ]
    assert _messages(cli_files["trajectory.mcap"]) == _messages(built_files["trajectory.mcap"])
    a, b = json.loads(cli_files["replan.json"]), json.loads(built_files["replan.json"])
    assert a["event"].pop("name") != b["event"].pop("name")
    assert a == b
    a, b = json.loads(cli_files["manifest.json"]), json.loads(built_files["manifest.json"])
    assert a["replan"]["event"].pop("name") != b["replan"]["event"].pop("name")
    assert a["artefacts"].pop("replan.json") != b["artefacts"].pop("replan.json")
    assert a["artefacts"].pop("trajectory.mcap") != b["artefacts"].pop("trajectory.mcap")
    assert a == b
