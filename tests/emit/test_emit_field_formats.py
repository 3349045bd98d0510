"""Files for the field: waypoint files read the way QGroundControl's text loader reads them,
the map (GeoJSON validated, KML parsed), the run sheet, the MCAP log's map and clock."""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import emit_scenario as S
import pytest
from fastkml import kml
from geojson_pydantic import FeatureCollection
from mcap.reader import make_reader

from missionc.emit import emit
from missionc.emit.autopilot import build_sorties, sample_fleet
from missionc.ir.mission import AltitudeMode, Firmware, Mission, Timing
from missionc.vehicle.mavlink import Cmd

KML = "{http://www.opengis.net/kml/2.2}"


def qgc_load_text(text: str) -> tuple[tuple[float, float, float] | None, list[list[str]]]:
    """A `.waypoints` file read by the rule of QGroundControl's text loader
    (MissionController::_loadTextMissionFile, MissionItem::load): the first line split on
    spaces is `QGC WPL 110` or `QGC WPL 120`; every further line is one item of exactly 12
    tab-separated fields, else the file is corrupt; in a 110 file the first item is the
    planned home position (its param5-7: lat, lon, alt) and the mission starts with the
    second; a 120 file has no home row. Returns (home, mission items as their fields)."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines = lines[:-1]  # the stream ends after the last line's newline
    version = lines[0].rstrip("\r").split(" ")
    assert len(version) == 3 and version[:2] == ["QGC", "WPL"] and version[2] in ("110", "120")
    rows = [ln.rstrip("\r").split("\t") for ln in lines[1:]]
    assert all(len(r) == 12 for r in rows), "the mission file is corrupted"
    if version[2] == "110":
        home = (float(rows[0][8]), float(rows[0][9]), float(rows[0][10]))
        return home, rows[1:]
    return None, rows


@pytest.fixture(scope="module", params=[Firmware.PX4, Firmware.ARDUPILOT], ids=str)
def px4_build(request: pytest.FixtureRequest) -> tuple[Mission, dict[str, bytes], dict]:  # type: ignore[type-arg]
    m, p, t, v = S.build(firmware=request.param, altitude_mode=AltitudeMode.RELATIVE)
    m = dataclasses.replace(
        m, timing=dataclasses.replace(m.timing, start="2026-05-04T07:30:00+02:00")
    )
    e = emit(m, p, t, v, tool_version="0.1.0")
    builds, _ = build_sorties(m, p, sample_fleet(m, t))
    return m, dict(e.artefacts()), builds


def test_qgroundcontrol_loads_the_takeoff_of_every_firmware(
    px4_build: tuple[Mission, dict[str, bytes], dict],  # type: ignore[type-arg]
) -> None:
    m, out, builds = px4_build
    for (drone, k), b in builds.items():
        home, items = qgc_load_text(out[f"{drone}/sortie-{k}.waypoints"].decode("ascii"))
        sm = b.mission
        # Home is the pad, not the take-off; the mission is every item, take-off included.
        assert home == (sm.home_lat_e7 / 1e7, sm.home_lon_e7 / 1e7, pytest.approx(sm.home_alt_amsl))
        assert [int(r[3]) for r in items] == [it.command for it in sm.items]
        first = 1 if items[0][3] == str(int(Cmd.NAV_DELAY)) else 0
        assert int(items[first][3]) == Cmd.NAV_TAKEOFF
    del m


def test_without_the_home_row_qgroundcontrol_would_lose_the_takeoff(
    px4_build: tuple[Mission, dict[str, bytes], dict],  # type: ignore[type-arg]
) -> None:
    """The reader can fail: a 110 file that starts with the take-off (the old PX4 files)
    loses it to the home position."""
    _m, out, _builds = px4_build
    text = out["d2/sortie-0.waypoints"].decode("ascii").split("\n")
    old = "\n".join([text[0], *text[2:]])
    _home, items = qgc_load_text(old)
    assert Cmd.NAV_TAKEOFF not in [int(r[3]) for r in items]


def test_map_geojson_is_valid_and_complete(
    px4_build: tuple[Mission, dict[str, bytes], dict],  # type: ignore[type-arg]
) -> None:
    m, out, builds = px4_build
    doc = json.loads(out["map.geojson"])
    fc = FeatureCollection.model_validate(doc)  # RFC 7946 shapes, rings closed, ≥ 4 points
    kinds = [f.properties["kind"] for f in fc.features if f.properties]
    assert kinds.count("tower") == len(m.powerline.towers)  # type: ignore[union-attr]
    wires = m.powerline.wires  # type: ignore[union-attr]
    assert kinds.count("wire") == sum(not w.phase for w in wires)
    assert kinds.count("conductor") == sum(w.phase for w in wires)
    assert kinds.count("station") == len(m.stations) and kinds.count("workspace") == 1
    assert kinds.count("target") == len(m.targets)
    paths = [f for f in doc["features"] if f["properties"]["kind"] == "autopilot_path"]
    assert len(paths) == len(builds)
    for f in paths:
        p = f["properties"]
        b = builds[(p["drone"], p["sortie"])]
        assert p["takeoff"] == pytest.approx(b.mission.flown.takeoff, abs=1e-3)
        assert p["takeoff_time"].startswith("2026-05-04T07:")
        assert p["files"] == [
            f"{p['drone']}/sortie-{p['sortie']}.plan",
            f"{p['drone']}/sortie-{p['sortie']}.waypoints",
        ]
        assert len(f["geometry"]["coordinates"]) == len(b.mission.flown.nodes)
        lon, lat, _alt = f["geometry"]["coordinates"][0]
        assert (round(lat * 1e7), round(lon * 1e7)) == (
            b.mission.home_lat_e7,
            b.mission.home_lon_e7,
        )
    for f in doc["features"]:  # exterior rings counter-clockwise (RFC 7946, 3.1.6)
        if f["geometry"]["type"] == "Polygon":
            ring = f["geometry"]["coordinates"][0]
            area = sum(a[0] * b[1] - b[0] * a[1] for a, b in itertools.pairwise(ring))
            assert area > 0


def test_map_kml_parses_with_a_folder_per_drone(
    px4_build: tuple[Mission, dict[str, bytes], dict],  # type: ignore[type-arg]
) -> None:
    m, out, builds = px4_build
    doc = kml.KML.from_string(out["map.kml"])
    [document] = list(doc.features)
    names = [f.name for f in document.features]
    drones = sorted({d for d, _k in builds})
    assert names == ["line and stations", *drones]
    root = ET.fromstring(out["map.kml"])
    for folder in root.iter(f"{KML}Folder"):
        name = folder.findtext(f"{KML}name")
        if name in drones:
            paths = [
                pm
                for pm in folder.iter(f"{KML}Placemark")
                if pm.find(f".//{KML}LineString") is not None
            ]
            assert len(paths) == sum(1 for d, _k in builds if d == name)
            assert all(pm.find(f"{KML}TimeSpan") is not None for pm in paths)
    del m


def test_run_sheet_lists_every_sortie_with_local_times(
    px4_build: tuple[Mission, dict[str, bytes], dict],  # type: ignore[type-arg]
) -> None:
    m, out, builds = px4_build
    rows = list(csv.DictReader(io.StringIO(out["runsheet.csv"].decode())))
    assert len(rows) == len(builds)
    assert [float(r["takeoff_s"]) for r in rows] == sorted(float(r["takeoff_s"]) for r in rows)
    for r in rows:
        b = builds[(r["drone"], int(r["sortie"]))]
        assert r["plan_file"] in out and r["waypoints_file"] in out
        assert int(r["items"]) == len(b.mission.items)
        assert r["takeoff_time"].startswith("2026-05-04T07:30") and r["takeoff_time"].endswith(
            "+02:00"
        )
        sortie = next(
            s
            for dp in S.build()[1].drones
            for s in dp.sorties
            if (s.drone, s.index) == (r["drone"], int(r["sortie"]))
        )
        assert r["diverters"].split() == list(sortie.targets)
    md = out["runsheet.md"].decode()
    assert "07:30:00 (t = 0 s)" in md and ("GF_MAX_VER_DIST" in md or "FENCE_ALT_MAX" in md)
    del m


def test_mcap_log_starts_at_the_start_time_and_carries_the_map(
    px4_build: tuple[Mission, dict[str, bytes], dict],  # type: ignore[type-arg]
) -> None:
    _m, out, _builds = px4_build
    reader = make_reader(io.BytesIO(out["trajectory.mcap"]))
    t0 = 1777872600 * 10**9  # 2026-05-04T05:30:00Z
    first = {}
    for _schema, channel, message in reader.iter_messages(log_time_order=True):
        first.setdefault(channel.topic, message)
    assert min(msg.log_time for msg in first.values()) == t0
    geo = json.loads(first["/map"].data)["geojson"]
    assert json.loads(geo) == json.loads(out["map.geojson"])
    scene = json.loads(first["/scene"].data)
    texts = [t["text"] for e in scene["entities"] for t in e["texts"]]
    assert "tw1" in texts and "rs1" in texts and "t1" in texts


def test_no_start_time_keeps_the_mission_clock() -> None:
    m, p, t, v = S.build()
    assert m.timing == Timing(
        m.timing.horizon,
        m.timing.t_install,
        m.timing.t_refill,
        m.timing.period,
        m.timing.sample_period,
    )
    out = emit(m, p, t, v, tool_version="0.1.0").artefacts()
    reader = make_reader(io.BytesIO(out["trajectory.mcap"]))
    assert min(msg.log_time for _s, _c, msg in reader.iter_messages()) == 0
    assert "t = 0 s" in out["runsheet.md"].decode()
    paths = [
        f for f in json.loads(out["map.geojson"])["features"] if f["id"].startswith("autopilot")
    ]
    assert paths and all("takeoff_time" not in f["properties"] for f in paths)


def test_line_1span_three_diverter_sortie_fits_25_items(tmp_path: Path) -> None:
    """A three-diverter sortie on the one-span line, optimised and verified: at most 25
    items, home row included (the space-time reduction made 88)."""
    from missionc import api

    root = Path(__file__).resolve().parents[2]
    text = (root / "fixtures" / "line_1span.yaml").read_text()
    text = text.replace("keep_clear: 10 m", "keep_clear: 134 m")  # 3 diverters mid-span
    lines = [
        ln
        for ln in text.splitlines()
        if not ln.lstrip().startswith(("- {name: d2", "- {name: d3", "pad: [79"))
    ]
    text = "\n".join(lines)
    f = tmp_path / "line_1span.yaml"
    f.write_text(text)
    r = api.build(f, tmp_path / "out", events=False)
    assert r.verdict is not None and r.verdict.satisfied
    doc = json.loads((r.folder / "manifest.json").read_text())
    [sortie] = doc["plan"]["drones"]["d1"]["sorties"]
    assert len(sortie["targets"]) == 3
    rows = (r.folder / "d1" / "sortie-0.waypoints").read_text().splitlines()[1:]
    assert sortie["export"]["items"] + 1 == len(rows) <= 25
