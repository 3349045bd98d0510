"""One NLP of the trajectory stage as a value: everything its solve reads, and nothing more.

Input: the stage's mission, windows, clauses and current state, the group of drones to solve,
the positions of the drones held constant and the settings. Output: a `SolveTask` holding the
group's view of them:
- the mission without the targets the group does not hold (each drone's targets reach its
  NLP through its windows), without its events (replanning's), its description and the name
  and sha256 of its source file;
- the windows of the group's drones;
- the clauses of the group's drones (workspace, obstacles, holds, the separation of every
  pair with a drone of the group) and every requirement;
- the start (positions, velocities at the waypoints) of the group's drones;
- the dense positions of every drone held constant (all the others: the conflict re-solves
  read all of them);
- the settings.

The solve is a pure function of the task (`coupling.solve_task`), in this process or in a
worker, and the task is the cache key of its result (`parallel.GroupRunner`), so a solution is
read from the cache only when everything it was computed from is unchanged: its windows, the
obstacles, its limits, the drones it was solved against.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Mission
from missionc.trajectory.box_windows import DroneWindows
from missionc.trajectory.clauses import NlpClauses
from missionc.trajectory.settings import TrajectorySettings

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class SolveTask:
    """The group's view of the stage's inputs (see the module docstring)."""

    mission: Mission
    windows: Mapping[str, DroneWindows]
    clauses: NlpClauses
    group: tuple[str, ...]
    start: Mapping[str, tuple[FloatArray, FloatArray]]
    constant: Mapping[str, FloatArray]
    settings: TrajectorySettings


def mission_view(mission: Mission, windows: Mapping[str, DroneWindows]) -> Mission:
    """The mission as the NLP of the drones of `windows` reads it."""
    held = {w.name for dw in windows.values() for w in dw.windows}
    return dataclasses.replace(
        mission,
        targets=tuple(t for t in mission.targets if t.name in held),
        events=(),
        description="",
        source_file="",
        source_sha256="",
    )


def clauses_view(clauses: NlpClauses, group: tuple[str, ...]) -> NlpClauses:
    """The clauses of the drones of `group`, the separation of their pairs, every requirement."""
    members = set(group)
    return dataclasses.replace(
        clauses,
        workspace={d: clauses.workspace[d] for d in group if d in clauses.workspace},
        obstacles={d: clauses.obstacles[d] for d in group if d in clauses.obstacles},
        holds={d: clauses.holds[d] for d in group if d in clauses.holds},
        radii={pair: r for pair, r in clauses.radii.items() if members & set(pair)},
    )


def group_task(
    mission: Mission,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    group: tuple[str, ...],
    start: Mapping[str, tuple[FloatArray, FloatArray]],
    constant: Mapping[str, FloatArray],
    settings: TrajectorySettings,
) -> SolveTask:
    """The task of solving `group` against `constant` (see the module docstring)."""
    own = {d: windows[d] for d in group}
    return SolveTask(
        mission=mission_view(mission, own),
        windows=own,
        clauses=clauses_view(clauses, group),
        group=group,
        start={d: start[d] for d in group},
        constant={d: constant[d] for d in sorted(constant) if d not in group},
        settings=settings,
    )
