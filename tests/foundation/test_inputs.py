"""The files a mission names are read relative to it, as data, and copied for the build
folder: a tower CSV above the mission's folder keeps its place under source/, an absolute
path is MC231, a FIFO is not opened, and CSV diagnostics quote the CSV."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from missionc.check.mission_file import load_mission_files
from missionc.diagnostics import MissionError, render_human

DATA = Path(__file__).resolve().parents[1] / "build" / "data"


def _mission(tmp_path: Path, ref: str) -> Path:
    folder = tmp_path / "lines" / "north"
    folder.mkdir(parents=True)
    text = (DATA / "small_geo.yaml").read_text().replace("survey/towers.csv", ref)
    (folder / "m.yaml").write_text(text)
    return folder / "m.yaml"


def test_a_csv_above_the_mission_keeps_its_place_under_source(tmp_path: Path) -> None:
    mission = _mission(tmp_path, "../towers.csv")
    shutil.copy(DATA / "survey" / "towers.csv", tmp_path / "lines" / "towers.csv")
    loaded = load_mission_files(mission)
    assert set(loaded.files) == {"m.yaml", "../towers.csv"}
    assert loaded.stored.mission == "source/north/m.yaml"
    assert set(loaded.stored.files) == {"source/north/m.yaml", "source/towers.csv"}
    assert [i.path for i in loaded.mission.inputs] == ["../towers.csv"]


@pytest.mark.parametrize("ref", ["/etc/passwd", "C:\\\\survey\\\\towers.csv"])
def test_a_csv_by_absolute_path_is_mc231(tmp_path: Path, ref: str) -> None:
    with pytest.raises(MissionError) as err:
        load_mission_files(_mission(tmp_path, ref))
    [d] = err.value.diagnostics
    assert d.code == "MC231" and "not a relative path" in d.message
    assert d.span is not None and d.span.line == 7


def test_a_csv_that_is_a_fifo_is_mc231_without_blocking(tmp_path: Path) -> None:
    mission = _mission(tmp_path, "pipe.csv")
    os.mkfifo(mission.parent / "pipe.csv")
    with pytest.raises(MissionError) as err:
        load_mission_files(mission)
    [d] = err.value.diagnostics
    assert d.code == "MC231" and "regular file" in d.message, d.message


def test_csv_diagnostics_quote_the_csv(tmp_path: Path) -> None:
    mission = _mission(tmp_path, "towers.csv")
    (mission.parent / "towers.csv").write_text("name,lat,lon,ground,height\nta,50.0,4.0,ten,9\n")
    with pytest.raises(MissionError) as err:
        load_mission_files(mission)
    text = render_human(err.value.diagnostics, err.value.sources)
    assert "MC233" in text and "ta,50.0,4.0,ten,9" in text, text


@pytest.mark.parametrize("name", ["T\x07", "T\x1b[31m101", "x" * 65])
def test_a_csv_tower_name_is_printable_and_short(name: str) -> None:
    from missionc.check.towers_csv import read_towers_csv

    with pytest.raises(MissionError) as err:
        read_towers_csv(f"name,lat,lon,ground,height\n{name},50.0,4.0,10,9\n".encode(), "t.csv")
    [d] = err.value.diagnostics
    assert d.code == "MC233" and d.span is not None and (d.span.line, d.span.column) == (2, 1)


def test_more_csv_towers_than_the_limit_is_mc240() -> None:
    from missionc.check.towers_csv import read_towers_csv
    from missionc.syntax import limits

    rows = "".join(f"t{i},50.0,{4 + i * 1e-4:.4f},10,9\n" for i in range(limits.MAX_TOWERS + 5))
    with pytest.raises(MissionError) as err:
        read_towers_csv(("name,lat,lon,ground,height\n" + rows).encode(), "t.csv")
    [d] = err.value.diagnostics
    assert d.code == "MC240" and d.span is not None and d.span.line == limits.MAX_TOWERS + 2
