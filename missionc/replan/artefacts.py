"""The artefacts of a replanned build (for BUILD_DIR/replan/<event>/) and its record.

`replan_files(mission, plan, trajectory, event)` → (ReplanResult, files): `replan`, then
`replan_artefacts`, the paths relative to `replan_folder(event)` = `replan/<event name>`
inside the build folder.

Input of `replan_artefacts`: a ReplanResult. Output: {relative path: bytes}: everything
`emit` writes for the replanned mission, plan, trajectory and verdict (so the MCAP log shows
the original plan up to the event, whose trajectory prefix is the original one, and the new
plan after it), plus `replan.json`: the event, the fleet state at the event, what changed,
which MAVLink files are new (sorties that take off at or after the event: the ones to
upload), what to do with each sortie in flight at the event (keep it, or upload its new
mission after a time and make an item current: a redirected landing, a delay) and the new
verdict. The manifest, written once from the same records, has a `replan` section (the
event and what it changed) and the sha256 of replan.json. Deterministic: no timings in it.
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

from missionc.canonical import canonical_json
from missionc.emit import Emission, SortieExport, emit
from missionc.ir.events import Event, subject
from missionc.ir.events.record import event_record
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.replanner import ReplanResult, replan

MANIFEST_KEYS = ("event", "time_s", "left_over", "diff", "upload", "already_flown", "in_flight")
"""The keys of replan.json that the manifest's `replan` section repeats."""


def _in_flight(r: ReplanResult, drone: str, index: int, x: SortieExport | None) -> dict[str, Any]:
    """What to do with a sortie in flight at the event: keep flying it, or upload its new
    mission (its files) and resume it where `export.resume` says."""
    changed = any((d, i) == (drone, index) for d, i, _, _ in r.diff.retimed)
    resume = x.resume if changed and x is not None else None
    return {
        "drone": drone,
        "sortie": index,
        "action": "upload" if changed else "keep",
        "files": list(x.files) if changed and x is not None else [],
        "resume": None if resume is None else {"after": resume.after, "seq": resume.seq},
    }


def _state(r: ReplanResult) -> list[dict[str, Any]]:
    return [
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
    ]


def replan_document(r: ReplanResult, emission: Emission) -> dict[str, Any]:
    """The content of replan.json (see the module docstring), from the replan and what the
    export made of each of its sorties."""
    upload: list[str] = []
    flown: list[str] = []
    in_flight: list[dict[str, Any]] = []
    for p in r.plan.drones:
        for s in p.sorties:
            x = emission.sorties.get((p.drone, s.index))
            (upload if s.takeoff >= r.time else flown).extend(x.files if x else ())
            if s.takeoff < r.time < s.land and p.drone not in r.lost:
                in_flight.append(_in_flight(r, p.drone, s.index, x))
    return {
        "event": event_record(r.event),
        "time_s": r.time,
        "state": _state(r),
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
    (MC501–MC503) like `emit`."""
    e = r.event
    notes = [(r.time, line.strip()) for line in r.summary().splitlines() if line.strip()]
    emission = emit(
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
    doc = replan_document(r, emission)
    section = {k: doc[k] for k in MANIFEST_KEYS}
    return emission.artefacts(
        sections={"replan": section}, later={"replan.json": canonical_json(doc, indent=2)}
    )


def replan_folder(event: Event) -> str:
    """Where a replan's artefacts go, relative to the build folder: `replan/<event name>`."""
    return f"replan/{event.name}"


def replan_files(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    event: Event,
    *,
    tool_version: str,
    reserve_delay: float | None = None,
    unavailable: Collection[str] = (),
    closed: Collection[str] = (),
) -> tuple[ReplanResult, dict[str, bytes]]:
    """Replan after `event`: the result and its artefacts, paths relative to
    `build folder / replan_folder(event)`; `unavailable` (drones lost before) and `closed`
    (stations closed before, landing sites) as for `replan`. Raises MissionError (MC6xx,
    MC4xx, MC5xx)."""
    r = replan(
        mission,
        plan,
        trajectory,
        event,
        reserve_delay=reserve_delay,
        unavailable=unavailable,
        closed=closed,
    )
    return r, replan_artefacts(r, tool_version=tool_version)
