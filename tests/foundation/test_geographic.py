"""Geographic input: towers and stations by WGS84 latitude and longitude, a tower CSV with
diagnostics into it, the origin's default, a workspace around the line, `timing.start`, and
degrees pasted into metre fields."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pymap3d
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from missionc.check.mission_file import load_mission, load_mission_files, load_mission_text
from missionc.check.towers_csv import read_towers_csv
from missionc.diagnostics import MissionError
from missionc.emit.geo import to_geodetic
from missionc.vehicle.clock import epoch_ns, wall_time

ROOT = Path(__file__).resolve().parents[2]
GEO = ROOT / "fixtures" / "line_geo.yaml"
CSV = ROOT / "fixtures" / "line_geo_towers.csv"

MISSION = """mission: geo
{origin}workspace: {{margin: 20, height: 30}}
powerline:
{towers}  wires: [{{name: sw, sag: 0.5}}]
  conductors: []  # 12 m towers: a line without phase conductors
  spacing: 5
  keep_clear: 3
  hold: {{size: [0.6, 0.6, 0.6], above: 1.6}}
stations:
  - {{name: rs1, lat: 50.00005, lon: 4.0002, ground: 101.0, size: [6, 6, 1]}}
drones:
  - {{name: d1, start: rs1, capacity: 4, max_velocity: 2, max_acceleration: 1,
     pad: {{lat: 50.00006, lon: 4.0002}}}}
timing: {{horizon: 10 min, install: 3, refill: 5{start}}}
safety: {{separation: 1.0, epsilon: 0.05}}
"""
TOWERS = (
    "  towers:\n"
    "    - {name: ta, lat: 50.0, lon: 4.0, ground: 100.0, height: 12}\n"
    "    - {name: tb, lat: 50.0003, lon: 4.0004, ground: 103.5, height: 12}\n"
)


def _load(text: str, file: str = "geo.yaml") -> object:
    return load_mission_text(text, file)


def _errors(text: str, reader: object = None) -> list[tuple[str, int, int, str]]:
    with pytest.raises(MissionError) as info:
        load_mission_text(text, "geo.yaml", None, reader)  # type: ignore[arg-type]
    return [
        (d.code, d.span.line if d.span else 0, d.span.column if d.span else 0, d.message)
        for d in info.value.diagnostics
    ]


def test_towers_by_latitude_and_longitude_default_the_origin_to_the_first() -> None:
    m = load_mission_text(MISSION.format(origin="", towers=TOWERS, start=""), "geo.yaml")
    assert (m.origin.lat, m.origin.lon, m.origin.alt) == (50.0, 4.0, 100.0)
    ta, tb = m.powerline.towers if m.powerline else ()
    assert ta.base == (0.0, 0.0, 0.0)
    e, n, _u = pymap3d.geodetic2enu(50.0003, 4.0004, 103.5, 50.0, 4.0, 100.0)
    assert tb.base == pytest.approx((e, n, 3.5), abs=1e-6)  # ground altitude → base's up
    # Back to WGS84 as every emitter converts: the survey's coordinates, to 1e-7 degree.
    lat, lon, alt = to_geodetic(m.origin, np.array([tb.base]))
    assert (int(lat[0]), int(lon[0]), float(alt[0])) == (500003000, 40004000, 103.5)
    # The station stands on its ground, centred on its point; the pad at its centre height.
    rs1 = m.stations[0].box
    assert rs1.lo[2] == pytest.approx(1.0) and rs1.hi[2] == pytest.approx(2.0)
    assert rs1.size == pytest.approx((6.0, 6.0, 1.0))
    pad = m.drones[0].pad
    assert pad[2] == pytest.approx(1.5) and rs1.contains(pad)
    # The workspace: the towers' and the station's box, 20 m wider, 30 m above the floor.
    ws = m.workspace
    assert ws.lo[2] == 0.0 and ws.hi[2] == 30.0
    assert ws.lo[0] < -20 and ws.hi[0] > tb.base[0] + 20 and rs1.inside(ws)
    assert all(t.box.inside(ws) for t in m.targets) and m.targets


def test_an_origin_of_the_file_wins_and_towers_may_mix_forms() -> None:
    towers = TOWERS.replace(
        "    - {name: ta, lat: 50.0, lon: 4.0, ground: 100.0, height: 12}\n",
        "    - {name: ta, position: [0, 0, 0], height: 12}\n",
    )
    origin = "origin: {lat: 50.0, lon: 4.0, alt: 100.0}\n"
    m = load_mission_text(MISSION.format(origin=origin, towers=towers, start=""), "geo.yaml")
    assert m.powerline is not None and m.powerline.towers[1].base[2] == pytest.approx(3.5)


def test_no_origin_and_no_surveyed_tower_is_mc102() -> None:
    towers = "  towers:\n    - {name: ta, position: [0, 0], height: 12}\n" + (
        "    - {name: tb, position: [30, 0], height: 12}\n"
    )
    found = _errors(MISSION.format(origin="", towers=towers, start=""))
    assert found[0][0] == "MC102" and "origin" in found[0][3]


def test_degrees_pasted_into_positions_are_mc230_and_nothing_else() -> None:
    origin = "origin: {lat: 50.8503, lon: 4.3517, alt: 60}\n"
    towers = (
        "  towers:\n    - {name: ta, position: [50.8503, 4.3517], height: 12}\n"
        "    - {name: tb, position: [4.3551, 50.8522], height: 12}\n"
    )
    text = MISSION.format(origin=origin, towers=towers, start="").replace(
        "lat: 50.00005, lon: 4.0002, ground: 101.0, size: [6, 6, 1]",
        "min: [0, 0, 0], max: [6, 6, 1]",
    )
    text = text.replace("     pad: {lat: 50.00006, lon: 4.0002}}", "     }")
    found = _errors(text)
    assert [f[:3] for f in found] == [("MC230", 6, 28), ("MC230", 7, 28)]
    assert "latitude and longitude" in found[0][3]


def test_swapped_latitude_and_longitude_are_mc234() -> None:
    towers = TOWERS.replace("lat: 50.0003, lon: 4.0004", "lat: 4.0004, lon: 50.0003")
    found = _errors(MISSION.format(origin="", towers=towers, start=""))
    assert [f[0] for f in found] == ["MC234"] and "km from the origin" in found[0][3]


def test_a_tower_needs_ground_and_not_both_forms() -> None:
    towers = TOWERS.replace(", ground: 103.5", "")
    assert [f[0] for f in _errors(MISSION.format(origin="", towers=towers, start=""))] == ["MC102"]
    towers = TOWERS.replace("ground: 103.5,", "ground: 103.5, position: [1, 2],")
    found = _errors(MISSION.format(origin="", towers=towers, start=""))
    assert [f[0] for f in found] == ["MC102"] and "both" in found[0][3]


def test_the_line_geo_fixture_reads_its_csv_and_records_it() -> None:
    loaded = load_mission_files(GEO)
    m = loaded.mission
    assert [t.name for t in m.powerline.towers] == ["T101", "T102", "T103"]  # type: ignore[union-attr]
    assert m.powerline.towers[2].base[2] == pytest.approx(6.5)  # type: ignore[union-attr]
    data = CSV.read_bytes()
    assert [(i.path, i.sha256) for i in m.inputs] == [
        ("line_geo_towers.csv", hashlib.sha256(data).hexdigest())
    ]
    assert loaded.files == {"line_geo.yaml": GEO.read_bytes(), "line_geo_towers.csv": data}
    # Tower names point into the CSV.
    assert m.powerline.towers[0].span.file.endswith("line_geo_towers.csv")  # type: ignore[union-attr]
    assert m.powerline.towers[0].span.line == 4  # type: ignore[union-attr]


def _csv_errors(text: str) -> list[tuple[str, int, int]]:
    with pytest.raises(MissionError) as info:
        read_towers_csv(text.encode("utf-8"), "t.csv")
    return [(d.code, d.span.line, d.span.column) for d in info.value.diagnostics if d.span]


def test_tower_csv_diagnostics_point_at_the_cell() -> None:
    head = "name,lat,lon,ground,height\n"
    assert _csv_errors(head + "T1,37.1,-5.6,52.4 m,35\nT2,97.0,-5.6,50,35\n") == [("MC233", 3, 4)]
    assert _csv_errors(head + "T1,37.1,-5.6,five,35\n") == [("MC233", 2, 14)]
    assert _csv_errors(head + "T1,37.1,-5.6\n") == [("MC233", 2, 13)]
    assert _csv_errors(head + "T1,37.1,-5.6,52,35\nT1,37.2,-5.6,52,35\n") == [("MC202", 3, 1)]
    assert _csv_errors("name,lat,long,ground,height\n") == [("MC232", 1, 10)]
    assert _csv_errors("name,lat,lon,height\n") == [("MC232", 1, 1)]
    assert _csv_errors("\n# nothing\n") == [("MC232", 1, 1)]
    with pytest.raises(MissionError) as info:
        read_towers_csv(b"name,lat\n\xff\n", "t.csv")
    assert [(d.code, d.span.line, d.span.column) for d in info.value.diagnostics if d.span] == [
        ("MC231", 2, 1)
    ]


def test_tower_csv_of_a_spreadsheet_reads() -> None:
    text = (
        "\ufeff# exported\nName;Latitude;Longitude;Elevation;Height;footprint_along\n\n"
        '"T 1";37,4712;-5,641;52,4;"115 ft";4\n'
    )
    [t] = read_towers_csv(text.encode("utf-8"), "t.csv")
    assert (t.name, t.lat, t.lon, t.ground) == ("T 1", 37.4712, -5.641, 52.4)
    assert t.height == pytest.approx(115 * 0.3048) and t.footprint == (4.0, 2.0)
    assert (t.span.line, t.cells["lat"].column, t.cells["height"].column) == (4, 7, 27)


def test_csv_and_towers_together_or_neither_is_mc102(tmp_path: Path) -> None:
    towers = "  towers_csv: line.csv\n" + TOWERS
    found = _errors(MISSION.format(origin="", towers=towers, start=""))
    assert any(f[0] == "MC102" and "both" in f[3] for f in found)
    text = MISSION.format(origin="origin: {lat: 50, lon: 4, alt: 1}\n", towers="", start="")
    assert any(f[0] == "MC102" and "towers" in f[3] for f in _errors(text))


def test_a_missing_csv_is_mc231_at_its_name(tmp_path: Path) -> None:
    f = tmp_path / "m.yaml"
    f.write_text(MISSION.format(origin="", towers="  towers_csv: nowhere.csv\n", start=""))
    with pytest.raises(MissionError) as info:
        load_mission(f)
    [d] = info.value.diagnostics
    assert d.code == "MC231" and d.span is not None and (d.span.line, d.span.column) == (4, 15)


def test_timing_start_quoted_or_not_sets_the_wall_clock() -> None:
    for value in ("2026-05-04T07:30:00+02:00", '"2026-05-04T07:30:00+02:00"'):
        m = load_mission_text(
            MISSION.format(origin="", towers=TOWERS, start=f", start: {value}"), "geo.yaml"
        )
        assert m.timing.start == "2026-05-04T07:30:00+02:00"
        assert str(wall_time(m.timing, 90.0)) == "2026-05-04 07:31:30+02:00"
        assert epoch_ns(m.timing) == 1777872600 * 10**9  # 05:30 UTC
    found = _errors(MISSION.format(origin="", towers=TOWERS, start=", start: 2026-05-04T07:30"))
    assert found[0][0] == "MC102"
    found = _errors(MISSION.format(origin="", towers=TOWERS, start=", start: 2026-02-30T07:30:00Z"))
    assert found[0][0] == "MC102" and "not a date" in found[0][3]


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(alphabet=st.sampled_from(list('name,lat;on\tgrd37.-5"# \n\ufeffxé9')), max_size=200))
def test_tower_csv_reader_gives_towers_or_diagnostics(text: str) -> None:
    try:
        towers = read_towers_csv(text.encode("utf-8"), "fuzz.csv")
    except MissionError as exc:
        assert exc.diagnostics and all(d.code.startswith("MC") and d.span for d in exc.diagnostics)
    else:
        assert all(abs(t.lat) <= 90 and abs(t.lon) <= 180 for t in towers)
