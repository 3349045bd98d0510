"""Same input → same bytes, in separate processes (hash seeds differ)."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import emit_scenario as S

from missionc.canonical import canonical_json, fmt_e7, fmt_fixed, fmt_float
from missionc.emit import emit_artefacts

HERE = Path(__file__).resolve().parent

SCRIPT = """
import hashlib, sys
sys.path.insert(0, {here!r})
import emit_scenario as S
from missionc.emit import emit_artefacts
from missionc.ir.mission import Firmware
m, p, t, v = S.build(firmware=Firmware.{fw})
out = emit_artefacts(m, p, t, v, tool_version="0.1.0")
for k in sorted(out):
    print(k, hashlib.sha256(out[k]).hexdigest())
"""


def _run(fw: str, seed: str) -> str:
    env = {**os.environ, "PYTHONHASHSEED": seed}
    code = SCRIPT.format(here=str(HERE), fw=fw)
    res = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return res.stdout


def test_same_bytes_in_separate_processes() -> None:
    for fw in ("ARDUPILOT", "PX4"):
        a, b = _run(fw, "1"), _run(fw, "4242")
        # 10 artefacts, the map (GeoJSON, KML), the run sheet (md, csv) and the two state files
        assert a == b and a.count("\n") == 16
    m, p, t, v = S.build()
    here = emit_artefacts(m, p, t, v, tool_version="0.1.0")
    lines = [f"{k} {hashlib.sha256(here[k]).hexdigest()}" for k in sorted(here)]
    assert _run("ARDUPILOT", "7") == "\n".join(lines) + "\n"


def test_canonical_number_forms() -> None:
    assert fmt_float(2.0) == "2.0" and fmt_float(-0.0) == "0.0" and fmt_float(1e-9) == "0.0"
    assert fmt_float(-0.125) == "-0.125" and fmt_float(1 / 3) == "0.333333"
    assert fmt_fixed(-1e-9, 3) == "0.000" and fmt_fixed(2.5, 3) == "2.500"
    assert fmt_e7(-60020000) == "-6.0020000" and fmt_e7(374100001) == "37.4100001"
    assert fmt_e7(-5) == "-0.0000005"
    assert canonical_json({"b": 1, "a": [1.5, None, True]}) == b'{"a":[1.5,null,true],"b":1}'
    try:
        canonical_json(float("nan"))
    except ValueError:
        pass
    else:
        raise AssertionError("NaN must be refused")


def test_fast_pose_encoding_equals_canonical_json() -> None:
    import numpy as np

    from missionc.emit.mcap_log import pose_bytes, pose_message

    rng = np.random.default_rng(3)
    for _ in range(200):
        p = rng.normal(scale=100.0, size=3)
        yaw = float(rng.uniform(-4, 4))
        tn = int(rng.integers(0, 10**13))
        assert pose_bytes(tn, p, yaw) == canonical_json(pose_message(tn, p, yaw))
    assert pose_bytes(0, np.zeros(3), 0.0) == canonical_json(pose_message(0, np.zeros(3), 0.0))


def test_dropping_linear_samples_keeps_the_safety_verdict() -> None:
    import numpy as np

    from missionc.emit.autopilot import (
        build_sorties,
        drop_linear_samples,
        flown_positions,
        sample_fleet,
    )
    from missionc.verify.safety import check_safety

    for tol in (0.25, 5.0):
        m, p, t, _v = S.build(drones=("d1", "d2", "d3"), tolerance=tol)
        fleet = sample_fleet(m, t)
        builds, _ = build_sorties(m, p, fleet)
        flown = flown_positions(fleet, builds)
        t_k, p_k = drop_linear_samples(fleet.times, flown)
        assert len(t_k) < 0.5 * len(fleet.times)
        full = [(d.code, d.span) for d in check_safety(m, fleet.times, flown)]
        kept = [(d.code, d.span) for d in check_safety(m, t_k, p_k)]
        assert full == kept  # same findings (reported depths are per segment)
        # Every dropped sample lies on the straight segment between its kept neighbours.
        for name, path in flown.items():
            back = np.column_stack([np.interp(fleet.times, t_k, p_k[name][:, a]) for a in range(3)])
            assert np.max(np.abs(back - path)) < 1e-6


def test_the_manifest_is_written_once_with_what_came_after_the_build() -> None:
    import pytest

    from missionc.emit import emit

    m, p, t, v = S.build()
    emission = emit(m, p, t, v, tool_version="0.1.0")
    plain = emission.artefacts()
    assert plain == emit_artefacts(m, p, t, v, tool_version="0.1.0")
    assert emission.manifest(sections={}, later={}) == plain["manifest.json"]
    assert set(plain) == {*emission.files, "manifest.json"}
    later = {"replan/x/manifest.json": b"{}"}
    more = emission.artefacts(sections={"replans": {"x": None}}, later=later)
    doc, before = json.loads(more["manifest.json"]), json.loads(plain["manifest.json"])
    assert doc.pop("replans") == {"x": None}
    assert doc["artefacts"].pop("replan/x/manifest.json") == hashlib.sha256(b"{}").hexdigest()
    assert doc == before and more == {**plain, **later, "manifest.json": more["manifest.json"]}
    with pytest.raises(ValueError, match="already has a section `plan`"):
        emission.manifest(sections={"plan": {}})
