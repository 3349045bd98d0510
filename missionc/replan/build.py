"""Replanning a build folder: what `missionc replan BUILD_DIR --event ...` and `missionc build`
(for the events of the mission file, and `--contingencies`) need.

`load_build(build_dir)` → (Mission, Plan, Trajectory) of a finished build: the mission is
loaded again from the source recorded in `build_results.json` (MC606 when that file is gone
or its SHA-256 differs from the manifest's), and the plan and trajectory are computed again
by the deterministic assign and optimise stages (same input, same result; the build folder
keeps no loadable plan or trajectory).
`replan_files(mission, plan, trajectory, event, ...)` → (ReplanResult, {path: bytes}), the
paths relative to `replan_folder(event)` = `replan/<event name>` inside the build folder.
`events_of(mission)` → the events of the mission file.
"""

from __future__ import annotations

import json
from pathlib import Path

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Event, Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.artefacts import replan_artefacts
from missionc.replan.core import ReplanResult, replan


def _fail(message: str, hint: str) -> MissionError:
    return MissionError([Diagnostic("MC606", message, None, hint)])


def load_build(build_dir: str | Path) -> tuple[Mission, Plan, Trajectory]:
    """The mission, plan and trajectory of the build in `build_dir` (see the module doc)."""
    from missionc.assign import assign
    from missionc.syntax.load import load_mission
    from missionc.trajectory import optimise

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
    plan = assign(mission)
    return mission, plan, optimise(mission, plan)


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
