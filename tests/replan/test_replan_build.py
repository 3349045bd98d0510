"""Replanning a build folder: load_build, replan_files, MC606."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from missionc import __version__
from missionc.api import build
from missionc.diagnostics import MissionError
from missionc.replan import load_build, replan_files, replan_folder


def test_build_folder_round_trip(tmp_path: Path) -> None:
    res = build("fixtures/paper_mockup.yaml", tmp_path)
    m, p, tr = load_build(res.folder)
    assert m.name == "paper_mockup" and p.drones and tr.drones
    event = m.events[0]
    r, files = replan_files(m, p, tr, event, tool_version=__version__)
    assert r.verdict.satisfied
    assert replan_folder(event) == f"replan/{event.name}"
    doc = json.loads(files["replan.json"])
    assert doc["event"]["name"] == event.name


def test_mc606_for_a_folder_that_is_not_a_build(tmp_path: Path) -> None:
    with pytest.raises(MissionError) as err:
        load_build(tmp_path)
    assert err.value.diagnostics[0].code == "MC606"
