"""Replanning a build folder: what `missionc replan BUILD_DIR --event ...` and `missionc build`
(for the events of the mission file, and `--contingencies`) need.

`read_build(build_dir)` → BuildInputs (Mission, Plan, Trajectory of a finished build, and
where the plan came from): the mission is loaded again from the source recorded in
`build_results.json` (MC606 when that file is gone or its SHA-256 differs from the
manifest's); the plan and trajectory are read back, exactly, from `state/plan.json` and
`state/trajectory.json` (MC606 when a file is gone, its SHA-256 differs from the one the
manifest records, or it is malformed or of another mission). A folder built before the
state files existed (its manifest records none) falls back to computing the plan and
trajectory again with the deterministic assign and optimise stages, and says so in `note`.
`load_build(build_dir)` → (Mission, Plan, Trajectory), the same without the note.
`replan_files(mission, plan, trajectory, event, ...)` → (ReplanResult, {path: bytes}), the
paths relative to `replan_folder(event)` = `replan/<event name>` inside the build folder.
`events_of(mission)` → the events of the mission file.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.load import plan_from_data, trajectory_from_data
from missionc.ir.mission import Event, Mission
from missionc.ir.plan import Plan
from missionc.ir.state import STATE_PLAN, STATE_TRAJECTORY
from missionc.ir.trajectory import Trajectory
from missionc.replan.artefacts import replan_artefacts
from missionc.replan.core import ReplanResult, replan


def _fail(message: str, hint: str) -> MissionError:
    return MissionError([Diagnostic("MC606", message, None, hint)])


@dataclass(frozen=True)
class BuildInputs:
    """What replanning starts from. `from_state`: the plan and trajectory were read from the
    build folder; otherwise they were computed again, and `note` says so."""

    mission: Mission
    plan: Plan
    trajectory: Trajectory
    from_state: bool
    note: str | None = None


def _read_state(folder: Path, rel: str, sha256: str) -> object:
    try:
        data = (folder / rel).read_bytes()
    except OSError as exc:
        raise _fail(
            f"`{folder / rel}`, which the manifest records, is gone ({exc.strerror})",
            "build again before replanning",
        ) from exc
    if hashlib.sha256(data).hexdigest() != sha256:
        raise _fail(
            f"`{folder / rel}` changed since the build (its SHA-256 is not the manifest's)",
            "build again before replanning",
        )
    try:
        return json.loads(data)
    except ValueError as exc:
        raise _fail(f"`{folder / rel}` is not JSON ({exc})", "build again") from exc


def read_build(build_dir: str | Path) -> BuildInputs:
    """The mission, plan and trajectory of the build in `build_dir` (see the module doc)."""
    from missionc.syntax.load import load_mission

    folder = Path(build_dir)
    try:
        results = json.loads((folder / "build_results.json").read_text())
        manifest = json.loads((folder / "manifest.json").read_text())
    except (OSError, ValueError) as exc:
        raise _fail(
            f"`{folder}` is not a finished build folder ({exc})",
            "give the folder `missionc build` wrote, e.g. build/paper_mockup",
        ) from exc
    source = Path(results["source"])
    if not source.is_file():
        raise _fail(
            f"the mission file `{source}` of the build is gone",
            "run replan from the folder the build was made in, or build again",
        )
    mission = load_mission(source)
    want = manifest.get("mission", {}).get("source_sha256")
    if want and want != mission.source_sha256:
        raise _fail(
            f"the mission file `{source}` changed since the build",
            "build again before replanning",
        )
    hashes = manifest.get("artefacts", {})
    recorded = [rel for rel in (STATE_PLAN, STATE_TRAJECTORY) if rel in hashes]
    if not recorded:
        from missionc.assign import assign
        from missionc.trajectory import optimise

        plan = assign(mission)
        note = (
            f"`{folder}` has no {STATE_PLAN} (built by an older missionc): its plan and "
            "trajectory were computed again from the mission file; build again to replan "
            "from the saved state"
        )
        return BuildInputs(mission, plan, optimise(mission, plan), False, note)
    if len(recorded) == 1:
        raise _fail(
            f"the manifest of `{folder}` records {recorded[0]} but not the other state file",
            "build again before replanning",
        )
    plan = plan_from_data(
        _read_state(folder, STATE_PLAN, hashes[STATE_PLAN]), mission, where=str(folder / STATE_PLAN)
    )
    trajectory = trajectory_from_data(
        _read_state(folder, STATE_TRAJECTORY, hashes[STATE_TRAJECTORY]),
        mission,
        plan,
        where=str(folder / STATE_TRAJECTORY),
    )
    return BuildInputs(mission, plan, trajectory, True)


def load_build(build_dir: str | Path) -> tuple[Mission, Plan, Trajectory]:
    """The mission, plan and trajectory of the build in `build_dir` (see `read_build`)."""
    b = read_build(build_dir)
    return b.mission, b.plan, b.trajectory


def events_of(mission: Mission) -> tuple[Event, ...]:
    return mission.events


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
) -> tuple[ReplanResult, dict[str, bytes]]:
    """Replan after `event`: the result and its artefacts, paths relative to
    `build folder / replan_folder(event)`. Raises MissionError (MC6xx, MC4xx, MC5xx)."""
    r = replan(mission, plan, trajectory, event, reserve_delay=reserve_delay)
    return r, replan_artefacts(r, tool_version=tool_version)
