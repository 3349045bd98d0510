"""`manifest.json`: what was decided, in a stable, canonical form.

Input: Mission, Plan, Trajectory, Verdict, the built sorties, the other artefacts' bytes and
the tool version. Output: indented canonical JSON bytes (sorted keys, fixed floats, no
timestamps) valid against `schemas/manifest.schema.json`: the input's sha256, the plan
(sorties per drone with targets, stations, times and files), the verification (per
clause robustness, worst time and drone), the solvers' status and gaps, what the export
did per sortie (items, waypoints, largest deviation of the autopilot path) and the sha256
of every other artefact, `state/plan.json` and `state/trajectory.json` included (replanning
checks them before it trusts the state). `extend_manifest` adds what is decided after the
build itself: a replan's event and changes, the replans of the mission file's events, the
contingency table, and the sha256 of their files.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping

from missionc.canonical import canonical_json
from missionc.emit.autopilot import SortieBuild
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import Verdict

MANIFEST_SCHEMA_VERSION = "1.0.0"


def _num(x: float) -> float | None:
    """A finite float, or None (JSON null) for ±inf and NaN."""
    return float(x) if math.isfinite(x) else None


def sortie_paths(drone: str, index: int) -> tuple[str, str]:
    """Relative paths of a sortie's `.plan` and `.waypoints` files."""
    return f"{drone}/sortie-{index}.plan", f"{drone}/sortie-{index}.waypoints"


def manifest_document(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    verdict: Verdict,
    builds: Mapping[tuple[str, int], SortieBuild],
    artefacts: Mapping[str, bytes],
    *,
    tool_version: str,
    resume_at: float | None = None,
    home_row: bool = False,
) -> dict[str, object]:
    """The manifest as a JSON-ready dict. With `resume_at`, a sortie in flight then records
    where a new upload of its mission picks it up (`export.resume`: from when, and the
    sequence number of the item to make current, counting the home row when the firmware
    has one)."""
    drones: dict[str, object] = {}
    for dp in sorted(plan.drones, key=lambda p: p.drone):
        sorties = []
        for s in sorted(dp.sorties, key=lambda s: s.index):
            plan_file, wpl_file = sortie_paths(dp.drone, s.index)
            b = builds.get((dp.drone, s.index))
            resume: dict[str, object] | None = None
            if b is not None and resume_at is not None and s.takeoff < resume_at < s.land:
                point = b.mission.resume_point(resume_at)
                if point is not None:
                    resume = {"after": point[0], "seq": point[1] + (1 if home_row else 0)}
            sorties.append(
                {
                    "index": s.index,
                    "start_station": s.start_station,
                    "end_station": s.end_station,
                    "takeoff": s.takeoff,
                    "land": s.land,
                    "refill_end": s.refill_end,
                    "length": s.length,
                    "targets": list(s.targets),
                    "visits": [
                        {"target": v.target, "start": v.start, "end": v.end} for v in s.visits
                    ],
                    "files": {"plan": plan_file, "waypoints": wpl_file},
                    "export": None
                    if b is None
                    else {
                        "mission_start": b.mission.start_time,
                        "items": len(b.mission.items),
                        "waypoints": b.mission.waypoint_count,
                        "max_deviation": b.max_deviation,
                        "max_deviation_time": b.deviation_time,
                        "sortie_deviation": b.sortie_deviation,
                        "resume": resume,
                    },
                }
            )
        drones[dp.drone] = {
            "start_station": dp.start_station,
            "final_station": dp.final_station,
            "length": dp.length,
            "finish": dp.finish,
            "sorties": sorties,
        }
    clauses = {
        c.name: {
            "robustness": _num(c.robustness),
            "worst_time": _num(c.worst_time),
            "drone": c.drone,
        }
        for c in verdict.clauses
    }
    limits = [
        {
            "drone": lc.drone,
            "quantity": lc.quantity,
            "peak": lc.peak,
            "limit": lc.limit,
            "time": lc.time,
            "ok": lc.ok,
        }
        for lc in sorted(verdict.limits, key=lambda lc: (lc.drone, lc.quantity, lc.time))
    ]
    exp = mission.export
    return {
        "schema_version": MANIFEST_SCHEMA_VERSION,
        "tool": {"name": "missionc", "version": tool_version},
        "mission": {"name": mission.name, "source_sha256": mission.source_sha256},
        "plan": {
            "objective_kind": plan.objective_kind.value,
            "objective": _num(plan.objective),
            "total_distance": _num(plan.total_distance),
            "makespan": _num(plan.makespan),
            "drones": drones,
        },
        "verification": {
            "satisfied": verdict.satisfied,
            "robustness": _num(verdict.robustness),
            "epsilon": verdict.epsilon,
            "sample_period": verdict.sample_period,
            "clauses": clauses,
            "limits": limits,
        },
        "solver": {
            "assignment": {
                "status": plan.status.value,
                "objective": _num(plan.objective),
                "bound": _num(plan.bound),
                "gap": _num(plan.gap),
            },
            "trajectory": {
                "formulation": trajectory.formulation,
                "period": trajectory.period,
                "reports": [
                    {
                        "name": r.name,
                        "status": r.status,
                        "success": r.success,
                        "iterations": r.iterations,
                        "objective": _num(r.objective),
                    }
                    for r in trajectory.reports
                ],
            },
        },
        "export": {
            "firmware": exp.firmware.value,
            "altitude_mode": exp.altitude_mode.value,
            "cruise_speed": exp.cruise_speed,
            "nav_delay": exp.nav_delay,
            "path_tolerance": exp.path_tolerance,
        },
        "artefacts": {
            path: hashlib.sha256(data).hexdigest() for path, data in sorted(artefacts.items())
        },
    }


def write_manifest(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    verdict: Verdict,
    builds: Mapping[tuple[str, int], SortieBuild],
    artefacts: Mapping[str, bytes],
    *,
    tool_version: str,
    resume_at: float | None = None,
    home_row: bool = False,
) -> bytes:
    """The bytes of `manifest.json` (see `manifest_document`)."""
    doc = manifest_document(
        mission,
        plan,
        trajectory,
        verdict,
        builds,
        artefacts,
        tool_version=tool_version,
        resume_at=resume_at,
        home_row=home_row,
    )
    return canonical_json(doc, indent=2)


def extend_manifest(
    manifest: bytes,
    *,
    sections: Mapping[str, object] | None = None,
    files: Mapping[str, bytes] | None = None,
) -> bytes:
    """`manifest` (canonical bytes from `write_manifest`) with top-level `sections` added
    (`replan`, `replans`, `contingencies`) and the sha256 of `files` (paths relative to the
    build folder, written after the manifest) added to `artefacts`. Canonical again: parsing
    and re-writing canonical JSON gives the same bytes, so the result depends only on the
    inputs."""
    doc = json.loads(manifest)
    for key, value in (sections or {}).items():
        if key in doc:
            raise ValueError(f"the manifest already has a section `{key}`")
        doc[key] = value
    for path, data in sorted((files or {}).items()):
        doc["artefacts"][path] = hashlib.sha256(data).hexdigest()
    return canonical_json(doc, indent=2)
