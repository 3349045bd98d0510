"""The artefacts of a replanned build (for BUILD_DIR/replan/<event>/) and its record.

Input: a ReplanResult. Output: {relative path: bytes}: everything `emit_artefacts` writes for
the replanned mission, plan, trajectory and verdict (so the MCAP log shows the original plan
up to the event, whose trajectory prefix is the original one, and the new plan after it),
plus `replan.json`: the event, the fleet state at the event, what changed, which MAVLink
files are new (sorties that take off at or after the event: the ones to upload), what to do
with each sortie in flight at the event (keep it, or upload its new mission after a time and
make an item current: a redirected landing, a delay) and the new verdict. The manifest gains
a `replan` section (the event and what it changed) and the sha256 of replan.json.
Deterministic: no timings in it.
"""

from __future__ import annotations

import json
from typing import Any

from missionc.emit import emit_artefacts
from missionc.emit.canonical import canonical_json
from missionc.emit.manifest import extend_manifest, sortie_paths
from missionc.ir.events import subject
from missionc.ir.events.record import event_record
from missionc.replan.core import ReplanResult


def replan_document(r: ReplanResult, files: dict[str, bytes]) -> dict[str, Any]:
    """The content of replan.json (see the module docstring)."""
    upload: list[str] = []
    flown: list[str] = []
    in_flight: list[dict[str, Any]] = []
    manifest = json.loads(files["manifest.json"])["plan"]["drones"]
    retimed = {(d, i) for d, i, _, _ in r.diff.retimed}
    for p in r.plan.drones:
        for s in p.sorties:
            paths = [f for f in sortie_paths(p.drone, s.index) if f in files]
            (upload if s.takeoff >= r.time else flown).extend(paths)
            if s.takeoff < r.time < s.land and p.drone not in r.lost:
                entry = next(x for x in manifest[p.drone]["sorties"] if x["index"] == s.index)
                export = entry["export"] or {}
                changed = (p.drone, s.index) in retimed
                in_flight.append(
                    {
                        "drone": p.drone,
                        "sortie": s.index,
                        "action": "upload" if changed else "keep",
                        "files": paths if changed else [],
                        "resume": export.get("resume") if changed else None,
                    }
                )
    return {
        "event": event_record(r.event),
        "time_s": r.time,
        "state": [
            {
                "drone": s.drone,
                "position": list(s.position),
                "velocity": list(s.velocity),
                "payload": s.payload,
                "installed": list(s.installed),
                "sortie_in_flight": s.sortie,
                "station": s.station,
            }
            for s in r.applied.states
        ],
        "left_over": list(r.applied.targets),
        "candidates": [
            {"drone": c.drone, "station": c.station, "ready_s": c.ready}
            for c in r.applied.candidates
        ],
        "diff": r.diff.to_json(),
        "upload": sorted(upload),
        "already_flown": sorted(flown),
        "in_flight": in_flight,
        "makespan_s": r.plan.makespan,
        "verdict": {
            "satisfied": r.verdict.satisfied,
            "robustness_m": r.verdict.robustness,
            "epsilon_m": r.verdict.epsilon,
        },
    }


def replan_artefacts(r: ReplanResult, *, tool_version: str) -> dict[str, bytes]:
    """Every artefact of the replanned build plus replan.json. Raises MissionError
    (MC501–MC503) like `emit_artefacts`."""
    e = r.event
    notes = [(r.time, line.strip()) for line in r.summary().splitlines() if line.strip()]
    files = emit_artefacts(
        r.mission,
        r.plan,
        r.trajectory,
        r.verdict,
        tool_version=tool_version,
        resume_at=r.time,
        notes=notes,
        metadata={
            "event": e.name,
            "kind": e.kind,
            "time_s": f"{r.time:g}",
            "subject": subject(e),
            "lost": ",".join(r.lost),
        },
    )
    doc = replan_document(r, files)
    files["replan.json"] = canonical_json(doc, indent=2)
    keys = ("event", "time_s", "left_over", "diff", "upload", "already_flown", "in_flight")
    section = {k: doc[k] for k in keys}
    files["manifest.json"] = extend_manifest(
        files["manifest.json"],
        sections={"replan": section},
        files={"replan.json": files["replan.json"]},
    )
    return dict(sorted(files.items()))
