"""What the cache keys read: the tower CSV's contents, not its comments; never the wall
clock of t = 0 (only the emitted files read it, and they are never cached); the code,
firmware profiles and package version included."""

from __future__ import annotations

import shutil
from pathlib import Path

from scale_cases import TWO_STATIONS, artefacts, cache_stats, moved

from missionc import api
from missionc.cache import Cache, digest
from missionc.cache.version import source_digest
from missionc.check.mission_file import load_mission
from missionc.pipeline import stage_mission

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "missionc"
T102 = "T102,37.4721911,-5.6388462,55.1,35,4,4"


def _geo_copy(folder: Path) -> tuple[Path, Path]:
    for name in ("line_geo.yaml", "line_geo_towers.csv"):
        shutil.copy(ROOT / "fixtures" / name, folder / name)
    return folder / "line_geo.yaml", folder / "line_geo_towers.csv"


def _key(path: Path) -> str:
    return digest(stage_mission(load_mission(path)))


def test_the_tower_csv_contents_are_in_the_key_and_its_comments_are_not(tmp_path: Path) -> None:
    mission, csv = _geo_copy(tmp_path)
    before = _key(mission)
    text = csv.read_text()
    csv.write_text("# exported again\n" + text)
    assert _key(mission) == before
    csv.write_text(moved(text, T102, T102.replace(",35,", ",36,")))
    assert _key(mission) != before
    csv.write_text(moved(text, T102, T102.replace("-5.6388462", "-5.6388472")))
    assert _key(mission) != before


def test_the_start_time_is_not_in_the_key(tmp_path: Path) -> None:
    mission, _csv = _geo_copy(tmp_path)
    before = _key(mission)
    text = mission.read_text()
    mission.write_text(moved(text, "2026-05-04T07:30:00+02:00", "2026-05-05T06:00:00+02:00"))
    assert _key(mission) == before
    mission.write_text(moved(text, "horizon: 10 min", "horizon: 11 min"))
    assert _key(mission) != before


def test_a_new_start_time_with_a_warm_cache_gives_the_bytes_of_a_clean_build(
    tmp_path: Path,
) -> None:
    cache = tmp_path / "cache"
    timed = tmp_path / "two_stations.yaml"
    timing = "sample: 0.05 s}"
    text = TWO_STATIONS.read_text()
    timed.write_text(moved(text, timing, 'sample: 0.05 s, start: "2026-05-04T07:30:00+02:00"}'))
    first = api.build(timed, tmp_path / "first", cache=Cache(cache)).folder
    timed.write_text(moved(text, timing, 'sample: 0.05 s, start: "2026-06-01T05:00:00+02:00"}'))
    warm = api.build(timed, tmp_path / "warm", cache=Cache(cache)).folder
    clean = api.build(timed, tmp_path / "clean").folder
    assert cache_stats(warm)["hits"] == {"assign": 1, "optimise": 1}
    assert artefacts(warm) == artefacts(clean) != artefacts(first)


def _package_copy(folder: Path) -> Path:
    copy = folder / "missionc"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    return copy


def test_the_code_version_changes_with_the_firmware_profiles_and_the_version(
    tmp_path: Path,
) -> None:
    copy = _package_copy(tmp_path)
    before = source_digest(copy)
    assert before == source_digest(PACKAGE)
    firmware = copy / "vehicle" / "firmware.py"
    firmware.write_text(firmware.read_text() + "\n# a profile edited\n")
    assert source_digest(copy) != before
    firmware.write_bytes((PACKAGE / "vehicle" / "firmware.py").read_bytes())
    assert source_digest(copy) == before
    init = copy / "__init__.py"
    init.write_text(moved(init.read_text(), '__version__ = "', '__version__ = "9'))
    assert source_digest(copy) != before
