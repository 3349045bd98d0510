"""`manifest.json`: what was decided, in a stable, canonical form, assembled once from typed
data.

Input: Mission, Plan, Trajectory, Verdict, what the export made of each sortie
(`SortieExport`), the sha256 of every other artefact, the tool version, and the sections
decided after the build itself (`replan`: a replan's event and changes; `replans`: the
replans of the mission file's events; `contingencies`: the contingency table). Output:
indented canonical JSON bytes (sorted keys, fixed floats, no timestamps) valid against
`schemas/manifest.schema.json`: the input's sha256, the plan (sorties per drone with
targets, stations, times and files), the verification (per clause robustness, worst time
and drone), the solvers' status and gaps, what the export did per sortie (items, waypoints,
largest deviation of the autopilot path, where an upload picks a sortie in flight up) and
the sha256 of every other artefact, `state/plan.json` and `state/trajectory.json` included
(replanning checks them before it trusts the state).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass

from missionc.canonical import canonical_json
from missionc.emit.autopilot import SortieBuild
from missionc.ir.mission import Export, Mission
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie
from missionc.ir.plan_json import sortie_json
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import Verdict

MANIFEST_SCHEMA_VERSION = "1.0.0"

Json = dict[str, object]


def _num(x: float) -> float | None:
    """A finite float, or None (JSON null) for ±inf and NaN."""
    return float(x) if math.isfinite(x) else None


def sortie_paths(drone: str, index: int) -> tuple[str, str]:
    """Relative paths of a sortie's `.plan` and `.waypoints` files."""
    return f"{drone}/sortie-{index}.plan", f"{drone}/sortie-{index}.waypoints"


@dataclass(frozen=True, slots=True)
class Resume:
    """Where a new upload picks a sortie in flight up: after `after` (s, mission time), with
    item `seq` made current (MISSION_SET_CURRENT, counting the home row when the firmware
    has one)."""

    after: float
    seq: int


@dataclass(frozen=True, slots=True)
class SortieExport:
    """What the export made of one sortie: its two mission files, its autopilot mission
    (start, items, waypoints), how far the autopilot path strays from the trajectory, and
    where an upload resumes it at the replan's event time (None when not in flight then)."""

    drone: str
    index: int
    files: tuple[str, str]
    mission_start: float
    items: int
    waypoints: int
    max_deviation: float
    max_deviation_time: float
    sortie_deviation: float
    resume: Resume | None = None


def sortie_export(
    drone: str,
    sortie: Sortie,
    b: SortieBuild,
    *,
    resume_at: float | None = None,
    home_row: bool = False,
) -> SortieExport:
    """The record of one built sortie. With `resume_at` (a replan's event time) and the
    sortie in flight then, where a new upload of its mission picks it up."""
    resume = None
    if resume_at is not None and sortie.takeoff < resume_at < sortie.land:
        point = b.mission.resume_point(resume_at)
        if point is not None:
            resume = Resume(point[0], point[1] + (1 if home_row else 0))
    return SortieExport(
        drone=drone,
        index=sortie.index,
        files=sortie_paths(drone, sortie.index),
        mission_start=b.mission.start_time,
        items=len(b.mission.items),
        waypoints=b.mission.waypoint_count,
        max_deviation=b.max_deviation,
        max_deviation_time=b.deviation_time,
        sortie_deviation=b.sortie_deviation,
        resume=resume,
    )


def _export_entry(x: SortieExport | None) -> Json | None:
    if x is None:
        return None
    return {
        "mission_start": x.mission_start,
        "items": x.items,
        "waypoints": x.waypoints,
        "max_deviation": x.max_deviation,
        "max_deviation_time": x.max_deviation_time,
        "sortie_deviation": x.sortie_deviation,
        "resume": None if x.resume is None else {"after": x.resume.after, "seq": x.resume.seq},
    }


def _sortie_entry(drone: str, s: Sortie, x: SortieExport | None) -> Json:
    plan_file, wpl_file = sortie_paths(drone, s.index)
    return {
        **sortie_json(s),
        "targets": list(s.targets),
        "files": {"plan": plan_file, "waypoints": wpl_file},
        "export": _export_entry(x),
    }


def _drone_entry(dp: DronePlan, exports: Mapping[tuple[str, int], SortieExport]) -> Json:
    return {
        "start_station": dp.start_station,
        "final_station": dp.final_station,
        "length": dp.length,
        "finish": dp.finish,
        "sorties": [
            _sortie_entry(dp.drone, s, exports.get((dp.drone, s.index)))
            for s in sorted(dp.sorties, key=lambda s: s.index)
        ],
    }


def plan_section(plan: Plan, exports: Mapping[tuple[str, int], SortieExport]) -> Json:
    """`plan`: the objective, and per drone its sorties with what the export made of them."""
    return {
        "objective_kind": plan.objective_kind.value,
        "objective": _num(plan.objective),
        "total_distance": _num(plan.total_distance),
        "makespan": _num(plan.makespan),
        "drones": {
            dp.drone: _drone_entry(dp, exports) for dp in sorted(plan.drones, key=lambda p: p.drone)
        },
    }


def verification_section(verdict: Verdict) -> Json:
    """`verification`: the verdict, per clause and per drone limit."""
    clauses = {
        c.name: {
            "robustness": _num(c.robustness),
            "worst_time": _num(c.worst_time),
            "drone": c.drone,
            "region": c.region,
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
    return {
        "satisfied": verdict.satisfied,
        "robustness": _num(verdict.robustness),
        "epsilon": verdict.epsilon,
        "sample_period": verdict.sample_period,
        "clauses": clauses,
        "limits": limits,
        "clearances": {
            c.kind: {
                "margin": _num(c.margin),
                "obstacle": c.obstacle,
                "drone": c.drone,
                "time": _num(c.time),
            }
            for c in verdict.clearances
        },
    }


def solver_section(plan: Plan, trajectory: Trajectory) -> Json:
    """`solver`: the assignment's status and gap, the trajectory solves' reports."""
    return {
        "assignment": {
            "status": plan.status.value,
            "objective": _num(plan.objective),
            "bound": _num(plan.bound),
            "bound_of": "every plan of the mission",
            "candidate_bound": _num(plan.candidate_bound),
            "candidate_bound_of": "the plans of the candidate sorties only",
            "gap": _num(plan.gap),
            "reproducible": plan.status is not SolveStatus.TIME_LIMIT,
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
    }


def export_section(exp: Export) -> Json:
    """`export`: the export options the mission files were written with."""
    return {
        "firmware": exp.firmware.value,
        "altitude_mode": exp.altitude_mode.value,
        "cruise_speed": exp.cruise_speed,
        "nav_delay": exp.nav_delay,
        "path_tolerance": exp.path_tolerance,
    }


def manifest_document(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    verdict: Verdict,
    exports: Mapping[tuple[str, int], SortieExport],
    artefacts: Mapping[str, bytes],
    *,
    tool_version: str,
    sections: Mapping[str, object] | None = None,
) -> Json:
    """The manifest as a JSON-ready dict: the sections of the module docstring, the sha256
    of each of `artefacts` (every other file, paths relative to the build folder) and the
    top-level `sections` decided after the build. ValueError when a section would replace
    one of the build's."""
    doc: Json = {
        "schema_version": MANIFEST_SCHEMA_VERSION,
        "tool": {"name": "missionc", "version": tool_version},
        "mission": {
            "name": mission.name,
            "source_sha256": mission.source_sha256,
            "inputs": [{"path": i.path, "sha256": i.sha256} for i in mission.inputs],
            "start": mission.timing.start,
        },
        "plan": plan_section(plan, exports),
        "verification": verification_section(verdict),
        "solver": solver_section(plan, trajectory),
        "export": export_section(mission.export),
        "artefacts": {
            path: hashlib.sha256(data).hexdigest() for path, data in sorted(artefacts.items())
        },
    }
    for key, value in (sections or {}).items():
        if key in doc:
            raise ValueError(f"the manifest already has a section `{key}`")
        doc[key] = value
    return doc


def write_manifest(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    verdict: Verdict,
    exports: Mapping[tuple[str, int], SortieExport],
    artefacts: Mapping[str, bytes],
    *,
    tool_version: str,
    sections: Mapping[str, object] | None = None,
) -> bytes:
    """The bytes of `manifest.json` (see `manifest_document`)."""
    doc = manifest_document(
        mission,
        plan,
        trajectory,
        verdict,
        exports,
        artefacts,
        tool_version=tool_version,
        sections=sections,
    )
    return canonical_json(doc, indent=2)
