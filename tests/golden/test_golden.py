"""End-to-end golden builds: every artefact of each fixture, in a canonical text form.

`make golden` (MISSIONC_UPDATE_GOLDEN=1) rewrites the files under tests/golden/<mission>/.
Text artefacts are compared whole; the MCAP log by its channels, message counts and a digest
of each channel's messages; pictures by their size, text labels and sha256; the report with
its inline pictures replaced by their sha256; dense trajectories (`trajectory.csv`,
`state/trajectory.json`) by row or waypoint count and digest (their size would drown a review diff).
`build_results.json` is excluded: it is the one unstable file.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
from pathlib import Path

import pytest
from mcap.reader import make_reader

from missionc import api

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
FIXTURES = ["paper_mockup", "line_1span"]
UPDATE = os.environ.get("MISSIONC_UPDATE_GOLDEN") == "1"


def canonical_text(rel: str, data: bytes) -> str:
    if rel.endswith(".mcap"):
        reader = make_reader(io.BytesIO(data), validate_crcs=True)
        channels: dict[str, tuple[str, int, hashlib._Hash]] = {}
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            name, count, digest = channels.get(
                channel.topic, (schema.name if schema else "", 0, hashlib.sha256())
            )
            digest.update(message.log_time.to_bytes(8, "little") + message.data)
            channels[channel.topic] = (name, count + 1, digest)
        lines = [
            f"{topic}\t{name}\t{count}\t{digest.hexdigest()[:16]}"
            for topic, (name, count, digest) in sorted(channels.items())
        ]
        return "\n".join(lines) + "\n"
    if rel.endswith("state/trajectory.json"):
        doc = json.loads(data)
        lines = [f"{d['drone']}\twaypoints\t{len(d['positions'])}" for d in doc["drones"]]
        lines += [f"period\t{doc['period']}", f"sha256\t{hashlib.sha256(data).hexdigest()}"]
        return "\n".join(lines) + "\n"
    if rel.endswith(".csv"):
        text = data.decode("utf-8")
        rows = text.splitlines()
        return (
            f"rows\t{len(rows)}\nheader\t{rows[0]}\nfirst\t{rows[1] if len(rows) > 1 else ''}"
            f"\nlast\t{rows[-1]}\nsha256\t{hashlib.sha256(data).hexdigest()}\n"
        )
    if rel.endswith(".svg"):
        text = data.decode("utf-8")
        labels = re.findall(r">([^<>\n]+)</text>", text)
        return (
            f"bytes\t{len(data)}\npaths\t{text.count('<path')}\nlabels\t{' | '.join(labels)}"
            f"\nsha256\t{hashlib.sha256(data).hexdigest()}\n"
        )
    if rel.endswith(".html"):
        text = data.decode("utf-8")
        svgs = re.findall(r"<svg.*?</svg>", text, flags=re.S)
        for svg in svgs:
            digest = hashlib.sha256(svg.encode()).hexdigest()[:16]
            text = text.replace(svg, f"<svg sha256={digest}/>")
        return text.replace("><", ">\n<")
    return data.decode("utf-8")


def _item_budget(folder: Path) -> None:
    """A pilot can check every mission on a tablet: 25 rows (home included) for three
    diverters, two more per further diverter (hold and release), whatever the firmware,
    not counting the speed changes (DO_CHANGE_SPEED, 178): those belong to the legs they
    precede, at most one each. A steep climb beside other drones' climbs is cut at timed
    waypoints whose speeds keep the separation (line_1span's first sorties: the room to the
    other drones is 0.5–2 m there), so a leg may need one; the firmware limits are 700 and
    2000 items."""
    manifest = json.loads((folder / "manifest.json").read_text())
    for drone in manifest["plan"]["drones"].values():
        for s in drone["sorties"]:
            rows = (folder / s["files"]["waypoints"]).read_text().splitlines()[1:]
            assert len(rows) == s["export"]["items"] + 1
            commands = [int(r.split("\t")[3]) for r in rows]
            speeds = commands.count(178)
            assert speeds <= commands.count(16) + 1, s["files"]["waypoints"]
            assert len(rows) - speeds <= 25 + 2 * (len(s["targets"]) - 3), s["files"]["waypoints"]


@pytest.mark.parametrize("mission", FIXTURES)
def test_golden_build(mission: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)  # spans name the file as given: relative, as in a user's repo
    result = api.build(Path("fixtures") / f"{mission}.yaml", tmp_path, emit=("plan", "stl"))
    folder = result.folder
    produced = {
        str(p.relative_to(folder)): canonical_text(str(p.relative_to(folder)), p.read_bytes())
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != "build_results.json"
    }
    _item_budget(folder)
    golden_dir = HERE / mission
    if UPDATE:
        if golden_dir.exists():
            for old in golden_dir.rglob("*.golden"):
                old.unlink()
        for rel, text in produced.items():
            target = golden_dir / f"{rel}.golden"
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text, encoding="utf-8")
    expected = {
        str(p.relative_to(golden_dir))[: -len(".golden")]: p.read_text(encoding="utf-8")
        for p in sorted(golden_dir.rglob("*.golden"))
    }
    assert sorted(produced) == sorted(expected), "the set of artefacts changed (make golden)"
    for rel in produced:
        assert produced[rel] == expected[rel], f"{mission}/{rel} differs from its golden"
