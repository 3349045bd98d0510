"""Event-based replanning: a drone fails or is late, a diverter fails to install, a station
closes → a new verified build.

`parse_event(text, mission) -> Event` (command-line syntax, `missionc.ir.events.text`);
`replan(mission, plan, trajectory, event) -> ReplanResult` (the event applied by its kind's
handler, `replan.handlers`, the left-over targets reassigned, merged, re-optimised,
verified); `replan_artefacts(result, ...) -> dict[str, bytes]` (for
BUILD_DIR/replan/<event>/); `contingencies(mission, plan, trajectory) ->
(ContingencyTable, files)` (every drone lost at every sortie boundary, replanned in full or
checked by the assignment only); `load_build(build_dir)` (a build folder, or a replanned one:
its events are re-applied in order, so events chain; `replan.build_folder`),
`replan_files(...)`, `replan_folder(event)` for the CLI.
"""

from __future__ import annotations

from missionc.ir.events.text import event_name, parse_event
from missionc.replan.artefacts import replan_artefacts, replan_files, replan_folder
from missionc.replan.build_folder import load_build
from missionc.replan.contingency import (
    ContingencyMode,
    ContingencyRow,
    ContingencyTable,
    contingencies,
)
from missionc.replan.replanner import ReplanDiff, ReplanResult, absorb, replan

__all__ = [
    "ContingencyMode",
    "ContingencyRow",
    "ContingencyTable",
    "ReplanDiff",
    "ReplanResult",
    "absorb",
    "contingencies",
    "event_name",
    "load_build",
    "parse_event",
    "replan",
    "replan_artefacts",
    "replan_files",
    "replan_folder",
]
