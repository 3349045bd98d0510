"""Many missions on a Dask LocalCluster: the bytes of serial builds (a tower CSV sent with its
mission), progress per mission, failures as diagnostics."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from scale_cases import TWO_STATIONS, artefacts, tiny_line

from missionc import api, cluster
from missionc.pipeline import BuildOptions

pytest.importorskip("distributed")
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    """A LocalCluster of two worker processes (one thread each) for the module."""
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as lc,
        Client(lc) as c,
    ):
        yield c


def _surveyed(folder: Path) -> Path:
    """The surveyed line (towers in a CSV beside it) in `folder`, with diverters every 70 m
    instead of 25 m (6 instead of 16), to keep the test short."""
    shutil.copy(ROOT / "fixtures" / "line_geo_towers.csv", folder / "line_geo_towers.csv")
    text = (ROOT / "fixtures" / "line_geo.yaml").read_text()
    assert text.count("spacing: 25 m") == 1
    (folder / "line_geo.yaml").write_text(text.replace("spacing: 25 m", "spacing: 70 m"))
    return folder / "line_geo.yaml"


def test_three_missions_on_a_local_cluster_give_the_bytes_of_serial_builds(
    tmp_path: Path, client: Any
) -> None:
    sources = [TWO_STATIONS, tiny_line(tmp_path, 2), _surveyed(tmp_path)]
    serial = [api.build(s, tmp_path / "serial").folder for s in sources]
    tasks = [
        cluster.MissionTask(
            api.read_mission_source(s),
            str(tmp_path / "cluster"),
            BuildOptions(),
            cache=str(tmp_path / "cache"),
        )
        for s in sources
    ]
    # the client sent the tower CSV with the mission: the workers need no copy of it
    (tmp_path / "line_geo_towers.csv").unlink()
    events: list[tuple[str, str]] = []
    results = cluster.build_many(tasks, client=client, progress=lambda m, s: events.append((m, s)))
    assert [r.folder for r in results] == [tmp_path / "cluster" / f.name for f in serial]
    for r, folder in zip(results, serial, strict=True):
        assert r.verdict is not None and r.verdict.satisfied
        assert artefacts(r.folder) == artefacts(folder)
    done = {m for m, s in events if s == "done"}
    assert done == {Path(s).stem for s in sources}
    # the workers shared the cache: a second run reads every stage back
    again = cluster.build_many(tasks, client=client)
    for r, folder in zip(again, serial, strict=True):
        assert artefacts(r.folder) == artefacts(folder)
    assert any((tmp_path / "cache" / "assign").rglob("*.entry"))


def test_a_mission_that_fails_on_the_cluster_comes_back_as_diagnostics(
    tmp_path: Path, client: Any
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        TWO_STATIONS.read_text().replace("horizon: 3 min", "horizon: 20 s"), encoding="utf-8"
    )
    task = cluster.MissionTask(api.read_mission_source(bad), str(tmp_path / "out"), BuildOptions())
    (result,) = cluster.build_many([task], client=client)
    assert isinstance(result, cluster.Failed)
    assert result.diagnostics and result.diagnostics[0].span is not None
    assert result.diagnostics[0].span.file == str(bad)
    assert not (tmp_path / "out" / "two_stations").exists()
