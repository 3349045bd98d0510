"""Every firmware the mission file may name has a profile, and the schemas list them all."""

from __future__ import annotations

import json
from pathlib import Path

from missionc.ir.mission import Firmware
from missionc.vehicle.firmware import PROFILES, profile_for

SCHEMAS = Path(__file__).resolve().parents[2] / "schemas"


def _enums(node: object) -> list[list[str]]:
    """Every `firmware` enum in a schema document."""
    out: list[list[str]] = []
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "firmware" and isinstance(value, dict) and "enum" in value:
                out.append(list(value["enum"]))
            out.extend(_enums(value))
    elif isinstance(node, list):
        for item in node:
            out.extend(_enums(item))
    return out


def test_every_firmware_has_a_profile() -> None:
    assert set(PROFILES) == set(Firmware)
    for firmware in Firmware:
        assert profile_for(firmware).firmware is firmware


def test_the_schemas_name_every_firmware_with_a_profile() -> None:
    names = sorted(f.value for f in Firmware)
    for schema in ("mission.schema.json", "manifest.schema.json"):
        enums = _enums(json.loads((SCHEMAS / schema).read_text(encoding="utf-8")))
        assert enums, schema
        assert all(sorted(e) == names for e in enums), (schema, enums)
