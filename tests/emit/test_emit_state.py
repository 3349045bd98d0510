"""The state files of a build: written by emit_artefacts, valid against their schemas, hashed
in the manifest, read back to the very plan and trajectory that were emitted."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import emit_scenario as S
import jsonschema

from missionc.emit import emit_artefacts
from missionc.statefiles.read import (
    PLAN_SCHEMA,
    TRAJECTORY_SCHEMA,
    plan_from_data,
    trajectory_from_data,
)
from missionc.statefiles.write import STATE_PLAN, STATE_TRAJECTORY

ROOT = Path(__file__).resolve().parents[2]


def test_emit_writes_the_exact_state_and_the_manifest_hashes_it() -> None:
    m, p, t, v = S.build()
    files = emit_artefacts(m, p, t, v, tool_version="0.1.0")
    manifest = json.loads(files["manifest.json"])
    for rel, schema_name in ((STATE_PLAN, PLAN_SCHEMA), (STATE_TRAJECTORY, TRAJECTORY_SCHEMA)):
        assert manifest["artefacts"][rel] == hashlib.sha256(files[rel]).hexdigest()
        schema = json.loads((ROOT / "schemas" / schema_name).read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        jsonschema.Draft202012Validator(schema).validate(json.loads(files[rel]))
    assert plan_from_data(json.loads(files[STATE_PLAN]), m) == p
    assert trajectory_from_data(json.loads(files[STATE_TRAJECTORY]), m, p) == t
    # one waypoint a line: the file grows by lines, not by one huge line
    lines = files[STATE_TRAJECTORY].decode().splitlines()
    assert max(len(line) for line in lines) < 200
    assert len(lines) > 2 * sum(len(d.positions) for d in t.drones)
    assert emit_artefacts(m, p, t, v, tool_version="0.1.0") == files
