"""Emission: (Mission, Plan, Trajectory, Verdict) → artefact bytes.

`emit_artefacts` returns {relative path: bytes}: per drone and sortie a QGroundControl
`.plan` and a `QGC WPL 110` `.waypoints` file, per drone `trajectory.csv`, the fleet's
`trajectory.mcap`, the exact plan and trajectory for replanning (`state/plan.json`,
`state/trajectory.json`, see `missionc.statefiles.write`) and `manifest.json` (which records the
sha256 of all the others). It raises `MissionError` with MC501 (the autopilot
path breaks a safety clause), MC502 (an item the firmware rejects) or MC503 (the waypoint
tolerance cannot be met) before anything is returned.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from missionc.diagnostics import MissionError
from missionc.emit.autopilot import build_sorties, check_flown, flown_positions, sample_fleet
from missionc.emit.manifest import sortie_paths, write_manifest
from missionc.emit.mcap_log import write_mcap
from missionc.emit.qgc_plan import write_plan
from missionc.emit.trajectory_csv import write_trajectory_csv
from missionc.emit.wpl import write_wpl
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import Spec
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import Verdict
from missionc.statefiles.write import state_files
from missionc.stl.lower import lower
from missionc.vehicle.firmware import profile_for

__all__ = ["emit_artefacts"]


def emit_artefacts(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    verdict: Verdict,
    *,
    tool_version: str,
    resume_at: float | None = None,
    notes: Sequence[tuple[float, str]] = (),
    metadata: Mapping[str, str] | None = None,
    spec: Spec | None = None,
) -> dict[str, bytes]:
    """Every artefact of a build, keyed by its path relative to the output folder. With
        `resume_at` (a replan's event time), the manifest says for each sortie in flight then
        when and at which item a new upload of its mission picks it up; `notes` and `metadata` go
        into the MCAP log (see `write_mcap`). `spec` is φ = `lower(mission)` (the pipeline's lowered
    spec, whose clause margins the log plots; lowered here when absent).

        Pure: the same inputs give the same bytes. Raises `MissionError` (MC501–MC503)."""
    profile = profile_for(mission.export.firmware)
    spec = spec if spec is not None else lower(mission)
    fleet = sample_fleet(mission, trajectory)
    builds, diags = build_sorties(mission, plan, fleet)
    if diags:
        raise MissionError(diags)
    flown = flown_positions(fleet, builds)
    diags = check_flown(mission, fleet.times, flown)
    if diags:
        raise MissionError(diags)
    out: dict[str, bytes] = {}
    for (drone, k), b in sorted(builds.items()):
        plan_file, wpl_file = sortie_paths(drone, k)
        out[plan_file] = write_plan(b.mission, mission.export, profile)
        out[wpl_file] = write_wpl(b.mission, profile)
    for name, s in sorted(fleet.drones.items()):
        out[f"{name}/trajectory.csv"] = write_trajectory_csv(fleet.times, s.pos, s.vel, s.acc)
    out["trajectory.mcap"] = write_mcap(
        mission,
        plan,
        verdict,
        spec,
        fleet,
        builds,
        tool_version=tool_version,
        notes=notes,
        metadata=metadata,
    )
    out.update(state_files(plan, trajectory))
    out["manifest.json"] = write_manifest(
        mission,
        plan,
        trajectory,
        verdict,
        builds,
        out,
        tool_version=tool_version,
        resume_at=resume_at,
        home_row=profile.home_row,
    )
    return dict(sorted(out.items()))
