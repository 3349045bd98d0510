"""A build in CI (no terminal): one line per stage with its time, JSON results with
`--format json`; and the surveyed line of `fixtures/line_geo.yaml` end to end."""

from __future__ import annotations

import csv
import hashlib
import io
import json
import re
from pathlib import Path

import pytest
from build_cases import MOCKUP, ROOT, run_cli
from fastkml import kml
from geojson_pydantic import FeatureCollection

GEO = ROOT / "fixtures" / "line_geo.yaml"
STAGE = re.compile(r"^  (\w+): (\w+) (\d+\.\d) s(, .*)?$")


def test_ci_build_prints_a_line_per_stage_and_json_results(tmp_path: Path) -> None:
    r = run_cli("build", str(MOCKUP), "-o", str(tmp_path), "--format", "json")
    assert r.returncode == 0, r.stderr
    lines = [STAGE.match(ln) for ln in r.stderr.splitlines()]
    assert all(lines), r.stderr
    stages = [m.group(2) for m in lines if m]
    assert stages[:6] == ["load", "lower", "assign", "optimise", "verify", "emit"]
    assign = next(m for m in lines if m and m.group(2) == "assign")
    assert assign.group(1) == "paper_mockup" and "sorties, optimal" in (assign.group(4) or "")
    [result] = json.loads(r.stdout)  # JSON on stdout on success too, nothing else
    assert result["mission"] == "paper_mockup" and result["verified"] is True
    assert result["folder"] == str(tmp_path / "paper_mockup")
    assert set(result["timings_s"]) >= {"load", "assign", "optimise", "verify", "emit"}


def test_check_prints_json_with_format_json() -> None:
    r = run_cli("check", str(GEO), "--format", "json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["mission"] == "line_geo" and doc["targets"] == 16
    assert doc["origin"] == {"lat": 37.4712, "lon": -5.641, "alt": 52.4}
    assert doc["inputs"][0]["path"] == "line_geo_towers.csv"


@pytest.fixture(scope="module")
def geo_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("geo")
    r = run_cli("build", str(GEO), "-o", str(out))
    assert r.returncode == 0, r.stderr + r.stdout
    assert "line_geo: verified" in r.stdout
    return out / "line_geo"


def test_surveyed_line_builds_verifies_and_maps(geo_build: Path) -> None:
    manifest = json.loads((geo_build / "manifest.json").read_text())
    assert manifest["verification"]["satisfied"] is True
    csv_bytes = (ROOT / "fixtures" / "line_geo_towers.csv").read_bytes()
    assert manifest["mission"]["inputs"] == [
        {"path": "line_geo_towers.csv", "sha256": hashlib.sha256(csv_bytes).hexdigest()}
    ]
    assert manifest["mission"]["start"] == "2026-05-04T07:30:00+02:00"
    doc = json.loads((geo_build / "map.geojson").read_text())
    fc = FeatureCollection.model_validate(doc)
    towers = [f for f in fc.features if f.properties and f.properties["kind"] == "tower"]
    # The towers stand where the survey says, at their ground altitude.
    rows = [
        r for r in csv.reader(io.StringIO(csv_bytes.decode())) if r and not r[0].startswith("#")
    ]
    for f, row in zip(towers, rows[1:], strict=True):
        lon, lat, alt = f.geometry.coordinates  # type: ignore[union-attr,misc]
        assert (f.properties or {})["name"] == row[0]
        assert (round(lat, 7), round(lon, 7), alt) == (float(row[1]), float(row[2]), float(row[3]))
    [document] = list(kml.KML.from_string((geo_build / "map.kml").read_bytes()).features)
    assert [f.name for f in document.features] == ["line and stations", "d1", "d2"]
    sheet = (geo_build / "runsheet.md").read_text()
    assert "07:30:00 (t = 0 s)" in sheet and "FENCE_ALT_MAX" in sheet
    for row in csv.DictReader(io.StringIO((geo_build / "runsheet.csv").read_text())):
        assert (geo_build / row["waypoints_file"]).is_file()
        assert row["takeoff_time"].startswith("2026-05-04T07:")
