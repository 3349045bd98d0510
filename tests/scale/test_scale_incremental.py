"""Incremental builds: a cached build gives the bytes of a clean one, an edit re-solves only
the drones whose inputs changed, and a bad cache entry never gives a wrong build."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from scale_cases import TWO_STATIONS, artefacts, cache_stats, moved

from missionc import api
from missionc.cache import Cache
from missionc.diagnostics import MissionError

W2 = "{name: w2, min: [20, 10, 8], max: [21, 11, 9]}"
W2_MOVED = "{name: w2, min: [22, 10, 8], max: [23, 11, 9]}"


def _build(src: Path, out: Path, cache: Path | None) -> Path:
    result = api.build(src, out, cache=Cache(cache) if cache is not None else None)
    return result.folder


@pytest.fixture(scope="module")
def clean(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    out = tmp_path_factory.mktemp("clean")
    return artefacts(_build(TWO_STATIONS, out, None))


def test_a_cached_build_gives_the_bytes_of_a_clean_one(
    tmp_path: Path, clean: dict[str, bytes]
) -> None:
    cache = tmp_path / "cache"
    first = _build(TWO_STATIONS, tmp_path / "a", cache)
    assert artefacts(first) == clean
    assert cache_stats(first)["hits"] == {}
    again = _build(TWO_STATIONS, tmp_path / "b", cache)
    assert artefacts(again) == clean
    assert cache_stats(again)["hits"] == {"assign": 1, "optimise": 1}


def test_an_edit_re_solves_only_the_drone_it_concerns(
    tmp_path: Path, clean: dict[str, bytes]
) -> None:
    cache = tmp_path / "cache"
    _build(TWO_STATIONS, tmp_path / "before", cache)
    edited = tmp_path / "two_stations.yaml"
    edited.write_text(moved(TWO_STATIONS.read_text(), W2, W2_MOVED), encoding="utf-8")
    incremental = _build(edited, tmp_path / "incremental", cache)
    fresh = _build(edited, tmp_path / "fresh", None)
    assert artefacts(incremental) == artefacts(fresh) != clean
    stats = cache_stats(incremental)
    # the east drone's NLP is read back; the west drone, whose target moved, is solved again
    assert stats["hits"] == {"trajectory_group": 1}
    assert stats["misses"] == {"assign": 1, "optimise": 1, "trajectory_group": 1}


def test_moving_lines_of_the_file_keeps_every_stage_cached(tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    _build(TWO_STATIONS, tmp_path / "before", cache)
    shifted = tmp_path / "two_stations.yaml"
    shifted.write_text("# a comment\n\n" + TWO_STATIONS.read_text(), encoding="utf-8")
    cached = _build(shifted, tmp_path / "cached", cache)
    assert artefacts(cached) == artefacts(_build(shifted, tmp_path / "fresh", None))
    assert cache_stats(cached)["hits"] == {"assign": 1, "optimise": 1}


def test_damaged_entries_are_computed_again(tmp_path: Path, clean: dict[str, bytes]) -> None:
    cache = tmp_path / "cache"
    _build(TWO_STATIONS, tmp_path / "before", cache)
    entries = sorted(cache.rglob("*.entry"))
    assert len(entries) >= 4  # assign, optimise, an NLP per drone
    for entry in entries:
        raw = bytearray(entry.read_bytes())
        raw[len(raw) // 2] ^= 0xFF
        entry.write_bytes(bytes(raw))
    again = _build(TWO_STATIONS, tmp_path / "again", cache)
    assert artefacts(again) == clean
    stats = cache_stats(again)
    assert stats["hits"] == {}
    assert stats["corrupt"] == {"assign": 1, "optimise": 1, "trajectory_group": 2}


def test_a_forged_entry_that_checks_out_is_caught_by_the_verifier(tmp_path: Path) -> None:
    """An entry rewritten with a matching sha256 (a forged cache) cannot pass an unsafe
    trajectory: the verify stage is never cached."""
    cache_dir = tmp_path / "cache"
    _build(TWO_STATIONS, tmp_path / "before", cache_dir)
    (entry,) = (cache_dir / "optimise").rglob("*.entry")
    key = entry.stem
    payload = entry.read_bytes().split(b"\n", 2)[2]
    data = json.loads(payload)
    drone = data["drones"][0]
    mid = len(drone["positions"]) // 2
    drone["positions"][mid] = [drone["positions"][mid][0], drone["positions"][mid][1], 60.0]
    Cache(cache_dir).put("optimise", key, json.dumps(data).encode())
    out = tmp_path / "forged"
    with pytest.raises(MissionError) as err:
        _build(TWO_STATIONS, out, cache_dir)
    assert {d.code for d in err.value.diagnostics} & {"MC401", "MC403", "MC406"}
    assert not (out / "two_stations").exists()
