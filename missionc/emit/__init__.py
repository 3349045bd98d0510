"""Emission: (Mission, Plan, Trajectory, Verdict) → artefact bytes.

`emit` returns an `Emission`: per drone and sortie a QGroundControl `.plan` and a
`QGC WPL 110` `.waypoints` file, per drone `trajectory.csv`, the fleet's `trajectory.mcap`,
the map of the build (`map.geojson`, `map.kml`), the crew's run sheet (`runsheet.md`,
`runsheet.csv`),
the exact plan and trajectory for replanning (`state/plan.json`, `state/trajectory.json`,
see `missionc.statefiles.write`), and the typed record of what the export made of each sortie
(`SortieExport`) that `manifest.json` (which records the sha256 of all the others) and a
replan's `replan.json` are assembled from. `Emission.artefacts(...)` writes the manifest,
once, with the sections and files decided after the build (a replan, the replans of the
mission file's events, the contingencies). `emit_artefacts` is `emit(...).artefacts()`.

It raises `MissionError` with MC501 (the autopilot path breaks a safety clause), MC502 (an
item the firmware rejects) or MC503 (the waypoint tolerance cannot be met) before anything
is returned.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from missionc.diagnostics import MissionError
from missionc.emit.autopilot import build_checked, sample_fleet
from missionc.emit.geojson import write_geojson
from missionc.emit.kml import write_kml
from missionc.emit.manifest import SortieExport, sortie_export, write_manifest
from missionc.emit.map_features import map_features
from missionc.emit.mcap_log import write_mcap
from missionc.emit.qgc_plan import write_plan
from missionc.emit.runsheet import write_runsheet_csv, write_runsheet_md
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

__all__ = ["Emission", "SortieExport", "emit", "emit_artefacts"]


@dataclass(frozen=True)
class Emission:
    """What the emit stage made of a verified build: every artefact but the manifest
    (`files`, by path relative to the output folder) and what the export made of each sortie
    (`sorties`, by drone and index), with the IR the manifest records."""

    mission: Mission
    plan: Plan
    trajectory: Trajectory
    verdict: Verdict
    files: Mapping[str, bytes]
    sorties: Mapping[tuple[str, int], SortieExport]
    tool_version: str

    def manifest(
        self,
        *,
        sections: Mapping[str, object] | None = None,
        later: Mapping[str, bytes] | None = None,
    ) -> bytes:
        """`manifest.json`: the build, the top-level `sections` decided after it and the
        sha256 of every file, `later` (written after the build, paths relative to the build
        folder) included."""
        return write_manifest(
            self.mission,
            self.plan,
            self.trajectory,
            self.verdict,
            self.sorties,
            {**self.files, **(later or {})},
            tool_version=self.tool_version,
            sections=sections,
        )

    def artefacts(
        self,
        *,
        sections: Mapping[str, object] | None = None,
        later: Mapping[str, bytes] | None = None,
    ) -> dict[str, bytes]:
        """Every file of the build folder: `files`, `later` and the manifest of both."""
        out = {**self.files, **(later or {})}
        out["manifest.json"] = self.manifest(sections=sections, later=later)
        return dict(sorted(out.items()))


def emit(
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
) -> Emission:
    """Every artefact of a build but the manifest, and the record of each sortie. With
    `resume_at` (a replan's event time), each sortie in flight then records when and at which
    item a new upload of its mission picks it up; `notes` and `metadata` go into the MCAP
    log (see `write_mcap`). `spec` is φ = `lower(mission)` (the pipeline's lowered spec, whose
    clause margins the log plots; lowered here when absent).

    Pure: the same inputs give the same bytes. Raises `MissionError` (MC501–MC503)."""
    profile = profile_for(mission.export.firmware)
    spec = spec if spec is not None else lower(mission)
    fleet = sample_fleet(mission, trajectory)
    builds, diags = build_checked(mission, plan, fleet)
    if diags:
        raise MissionError(diags)
    sorties = {(p.drone, s.index): s for p in plan.drones for s in p.sorties}
    records = {
        key: sortie_export(key[0], sorties[key], b, resume_at=resume_at, home_row=profile.home_row)
        for key, b in sorted(builds.items())
    }
    out: dict[str, bytes] = {}
    for key, b in sorted(builds.items()):
        plan_file, wpl_file = records[key].files
        out[plan_file] = write_plan(b.mission, mission, profile)
        out[wpl_file] = write_wpl(b.mission)
    features = map_features(mission, plan, builds)
    out["map.geojson"] = write_geojson(features, mission.name)
    out["map.kml"] = write_kml(features, mission.name)
    out["runsheet.md"] = write_runsheet_md(mission, plan, builds)
    out["runsheet.csv"] = write_runsheet_csv(mission, plan, builds)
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
    return Emission(
        mission, plan, trajectory, verdict, dict(sorted(out.items())), records, tool_version
    )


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
    """Every artefact of a build, the manifest included, keyed by its path relative to the
    output folder (see `emit`). Raises `MissionError` (MC501–MC503)."""
    return emit(
        mission,
        plan,
        trajectory,
        verdict,
        tool_version=tool_version,
        resume_at=resume_at,
        notes=notes,
        metadata=metadata,
        spec=spec,
    ).artefacts()
