"""A sortie of the Plan IR as JSON-ready data, written once for the three JSON forms of a
plan: `state/plan.json` (`missionc.statefiles.write`: exact, for replanning), `--emit-ir plan`
(`missionc.assign.export`: rounded, for people) and the manifest's plan section
(`missionc.emit.manifest`).

Input: a Sortie (or Visit). Output: a dict of its fields with the IR's own values (floats as
they are); each form adds what it records besides (the drone, the targets, the files) and
writes the numbers its way.
"""

from __future__ import annotations

from missionc.ir.plan import Sortie, Visit

Json = dict[str, object]


def visit_json(v: Visit) -> Json:
    return {"target": v.target, "start": v.start, "end": v.end}


def sortie_json(s: Sortie) -> Json:
    """Index, stations, take-off, landing, end of refill, length and visits of `s`."""
    return {
        "index": s.index,
        "start_station": s.start_station,
        "end_station": s.end_station,
        "takeoff": s.takeoff,
        "land": s.land,
        "refill_end": s.refill_end,
        "length": s.length,
        "visits": [visit_json(v) for v in s.visits],
    }
