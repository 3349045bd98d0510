"""The MCAP log (CRC-checked reader, every message against its schema) and the manifest."""

from __future__ import annotations

import hashlib
import io
import json
from collections import Counter
from pathlib import Path

import emit_scenario as S
import jsonschema
import pytest
from mcap.reader import make_reader

from missionc.emit import emit_artefacts

ROOT = Path(__file__).resolve().parents[2]


def strict(node: object) -> object:
    """A Foxglove schema read strictly: every property required, no other allowed (the
    official schemas leave both open; our messages must carry exactly their fields)."""
    if isinstance(node, dict):
        out = {k: strict(v) for k, v in node.items()}
        if "properties" in node and node.get("type") == "object":
            out["required"] = sorted(node["properties"])
            out["additionalProperties"] = False
        return out
    if isinstance(node, list):
        return [strict(v) for v in node]
    return node


@pytest.fixture(scope="module")
def artefacts() -> dict[str, bytes]:
    m, p, t, v = S.build()
    return emit_artefacts(m, p, t, v, tool_version="0.1.0")


def test_mcap_reads_with_crcs_and_messages_match_their_schemas(
    artefacts: dict[str, bytes],
) -> None:
    reader = make_reader(io.BytesIO(artefacts["trajectory.mcap"]), validate_crcs=True)
    header = reader.get_header()
    assert header.library == "missionc"
    summary = reader.get_summary()
    assert summary is not None and not summary.attachment_indexes
    validators: dict[int, jsonschema.protocols.Validator] = {}
    topics: Counter[str] = Counter()
    last = (-1, "")
    events: list[str] = []
    for schema, channel, message in reader.iter_messages(log_time_order=False):
        assert schema is not None and schema.encoding == "jsonschema"
        assert channel.message_encoding == "json"
        if schema.id not in validators:
            doc = json.loads(schema.data)
            jsonschema.Draft202012Validator.check_schema(doc)
            assert doc["title"] == schema.name
            if schema.name.startswith("foxglove."):  # the official schema, verbatim
                vendored = ROOT / "schemas" / "foxglove" / f"{schema.name.split('.')[1]}.json"
                assert doc == json.loads(vendored.read_text())
                doc = strict(doc)
            validators[schema.id] = jsonschema.Draft202012Validator(doc)
        body = json.loads(message.data)
        validators[schema.id].validate(body)
        key = (message.log_time, channel.topic)
        assert key >= last  # written in (time, topic) order
        last = key
        topics[channel.topic] += 1
        if "timestamp" in body:
            ts = body["timestamp"]
            assert ts["sec"] * 10**9 + ts["nsec"] == message.log_time
        if channel.topic == "/events":
            events.append(body["message"])
    k = int(S.HORIZON / 0.05) + 1
    assert topics["/scene"] == 1 and topics["/map"] == 1
    for d in ("d1", "d2"):
        assert topics[f"/drones/{d}/pose"] == k
        assert topics[f"/drones/{d}/location"] == int(S.HORIZON) + 1
        assert topics[f"/drones/{d}/state"] == int(S.HORIZON) + 1
    assert topics["/robustness"] == int(S.HORIZON) + 1
    assert "d1 takes off from rs1 (sortie 0)" in events
    assert "d1 installs a diverter at t5" in events
    assert "d1 refills at rs1 until t = 39 s" in events
    assert "d2 lands at rs2" in events
    assert sum(e.startswith("clause ") for e in events) == 3


def test_mcap_state_follows_the_plan(artefacts: dict[str, bytes]) -> None:
    reader = make_reader(io.BytesIO(artefacts["trajectory.mcap"]), validate_crcs=True)
    states = {
        m.log_time // 10**9: json.loads(m.data)
        for _s, _c, m in reader.iter_messages(topics=["/drones/d1/state"])
    }
    assert states[0]["phase"] == "ground" and states[0]["payload"] == 2
    assert states[15]["phase"] == "install" and states[15]["target"] == "t1"
    assert states[18]["payload"] == 1 and states[18]["target"] == "t2"
    assert states[36]["phase"] == "refill" and states[36]["payload"] == 0
    assert states[45]["payload"] == 2 and states[45]["sortie"] == 1
    # Holding 1.2 m above the wire box top (10.3 m), within ±0.3 m of the target box centre.
    assert states[15]["nearest_obstacle"] == "sw"
    assert states[15]["obstacle_distance"] == pytest.approx(0.9, abs=1e-6)
    assert states[15]["drone_distance"] == pytest.approx(10.0, abs=1e-6)  # d2 holds t3


def test_manifest_validates_and_records_the_build(artefacts: dict[str, bytes]) -> None:
    schema = json.loads((ROOT / "schemas" / "manifest.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    doc = json.loads(artefacts["manifest.json"])
    jsonschema.Draft202012Validator(schema).validate(doc)
    assert doc["mission"]["source_sha256"] == "0" * 63 + "1"
    assert doc["tool"] == {"name": "missionc", "version": "0.1.0"}
    assert doc["verification"]["clauses"]["obs"] == {
        "robustness": 0.3,
        "worst_time": 18.5,
        "drone": "d1",
        "region": "sw",
    }
    assert doc["solver"]["assignment"] == {
        "status": "optimal",
        "objective": 64.0,
        "bound": 64.0,
        "bound_of": "every plan of the mission",
        "candidate_bound": 0.0,
        "candidate_bound_of": "the plans of the candidate sorties only",
        "gap": 0.0,
        "reproducible": True,
    }
    d1 = doc["plan"]["drones"]["d1"]["sorties"]
    assert [s["targets"] for s in d1] == [["t1", "t2"], ["t5"]]
    assert d1[1]["export"]["mission_start"] == 39.0
    m = S.build()[0]
    for s in d1:  # in space: the path tolerance near obstacles, at most half the separation
        assert s["export"]["max_deviation"] <= max(0.25, m.safety.separation / 2) + 0.02
    for path, digest in doc["artefacts"].items():
        assert hashlib.sha256(artefacts[path]).hexdigest() == digest
    assert set(doc["artefacts"]) == set(artefacts) - {"manifest.json"}
    text = artefacts["manifest.json"].decode()
    assert text.endswith("}\n") and "NaN" not in text and "Infinity" not in text
    # Canonical: re-serialising with sorted keys keeps the key order.
    assert list(doc) == sorted(doc)


def test_trajectory_csv(artefacts: dict[str, bytes]) -> None:
    lines = artefacts["d1/trajectory.csv"].decode("ascii").split("\n")
    assert lines[0] == "t,x,y,z,vx,vy,vz,ax,ay,az" and lines[-1] == ""
    rows = [r.split(",") for r in lines[1:-1]]
    assert len(rows) == int(S.HORIZON / 0.05) + 1
    assert rows[0][:4] == ["0.000", "5.500000", "-7.500000", "0.500000"]
    assert rows[-1][0] == "70.000"
    assert all(len(r) == 10 for r in rows)
    assert not any(c.startswith("-0.000000") or c == "-0.000" for r in rows for c in r)
    # t = 15 s: holding t1 at (5, 0, 11.2).
    r = rows[300]
    assert r[0] == "15.000" and [float(c) for c in r[1:4]] == pytest.approx([5.0, 0.0, 11.2])


def test_robustness_topic_matches_the_stl_core(artefacts: dict[str, bytes]) -> None:
    import numpy as np

    from missionc.emit.autopilot import sample_fleet
    from missionc.emit.margins import clause_margins
    from missionc.stl.lower import lower
    from missionc.stl.robustness import evaluate
    from missionc.stl.signals import signals_from_plan

    m, p, t, _v = S.build()
    fleet = sample_fleet(m, t)
    full = np.arange(len(fleet.times), dtype=np.int64)
    margins = {c.name: c for c in clause_margins(lower(m), m, p, fleet, full)}
    assert {"ws[d1]", "obs[d2]", "dis[d1,d2]"} <= set(margins)
    pos = {d: s.pos for d, s in fleet.drones.items()}
    vel = {d: s.vel for d, s in fleet.drones.items()}
    exact = evaluate(lower(m), signals_from_plan(m, p, fleet.times, pos, vel))
    for name, c in margins.items():
        assert float(np.min(c.values)) == pytest.approx(exact.clause(name).robustness, abs=1e-12)
    reader = make_reader(io.BytesIO(artefacts["trajectory.mcap"]), validate_crcs=True)
    msgs = [json.loads(x.data) for _s, _c, x in reader.iter_messages(topics=["/robustness"])]
    assert set(msgs[0]["clauses"]) == {c.field for c in margins.values()}
    assert set(msgs[0]["kinds"]) == {c.kind for c in margins.values()} >= {"ws", "obs", "dis"}
    # At t = 15 s the drones hold t1 and t3, 10 m apart: separation margin 10 − 1 m.
    assert msgs[15]["clauses"]["dis_d1_d2"] == pytest.approx(9.0, abs=1e-6)
    assert min(x["margin"] for x in msgs) >= 0.0
