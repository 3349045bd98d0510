"""Every valid fixture checks; every broken fixture gives its code at its line and column."""

from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import pytest
import yaml

from missionc.check.mission_file import load_mission
from missionc.diagnostics import MissionError
from missionc.syntax.schema import load_schema

ROOT = Path(__file__).resolve().parents[2]
VALID = sorted((ROOT / "fixtures").glob("*.yaml"))
INVALID = sorted((ROOT / "fixtures" / "invalid").glob("*.yaml"))


@pytest.mark.parametrize("path", VALID, ids=lambda p: p.stem)
def test_valid_fixture_matches_schema_and_checks(path: Path) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator(load_schema()).validate(data)
    mission = load_mission(path)
    assert mission.name == data["mission"]
    assert mission.targets


def test_there_is_a_broken_fixture_per_code() -> None:
    assert len(INVALID) >= 20


@pytest.mark.parametrize("path", INVALID, ids=lambda p: p.stem)
def test_invalid_fixture_reports_expected_location(path: Path) -> None:
    header = path.read_bytes().split(b"\n", 1)[0].decode()
    m = re.fullmatch(r"# expect: (MC\d{3}) (?:(\S+):)?(\d+):(\d+)", header)
    assert m, f"{path.name} lacks an `# expect:` header"
    code, line, col = m.group(1), int(m.group(3)), int(m.group(4))
    file = m.group(2) or path.name  # a tower CSV's diagnostics point into the CSV
    assert path.stem == code
    with pytest.raises(MissionError) as info:
        load_mission(path)
    found = [
        (d.code, d.span.line if d.span else 0, d.span.column if d.span else 0)
        for d in info.value.diagnostics
    ]
    assert found == [(code, line, col)]
    assert all(d.hint for d in info.value.diagnostics), "every diagnostic carries a hint"
    assert all(Path(d.span.file).name == file for d in info.value.diagnostics if d.span)


def test_schema_describes_every_field() -> None:
    def walk(node: object, where: str) -> None:
        if isinstance(node, dict):
            props = node.get("properties", {})
            for k, v in props.items():
                assert "description" in v, f"{where}.{k} has no description"
                walk(v, f"{where}.{k}")
            for key in ("items", "$defs"):
                if key in node:
                    walk(node[key], f"{where}[{key}]")
            if "$defs" in node:
                for k, v in node["$defs"].items():
                    walk(v, f"$defs.{k}")

    walk(load_schema(), "mission")
    json.dumps(load_schema())
