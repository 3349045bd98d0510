"""Contingencies: every drone lost at every sortie boundary, and whether the fleet copes.

Input: a built Mission, Plan and Trajectory. Output: a `ContingencyTable`, one row per
(drone, boundary): the drone fails on the ground just before sortie k takes off (t = 0 for
the first sortie, else the landing of sortie k − 1) with LAND_AT_STATION, and the files of
each replan that verified (paths under `contingencies/<event name>/`).

Two depths (`ContingencyMode`):
- `replan` (the default): the replan `missionc replan` would make, in full (reassignment,
  trajectories, verification, artefacts), so a crew can upload it at once. A row is absorbed
  when the replan verifies; otherwise it says why (MC601 with the targets that remain, or the
  trajectory or verification code).
- `assign`: feasibility of the reassignment only, the narrow way (the other drones keep
  their plans and take more work after their last landing); quick, but a row it calls
  absorbed may still fail in the trajectory stage, and one it does not may be absorbed by a
  replan that also moves sorties not yet started.
Rows are independent: `jobs` > 1 computes them in separate processes, same result.
"""

from __future__ import annotations

import dataclasses
import enum
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from missionc.diagnostics import MissionError
from missionc.ir.events import DroneFailure, FailureMode
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.handlers import apply_event
from missionc.replan.replanner import absorb, complete_replan

FOLDER = "contingencies"
"""Where the replans of the table go, inside the build folder."""


class ContingencyMode(enum.Enum):
    REPLAN = "replan"
    ASSIGN = "assign"


@dataclass(frozen=True, slots=True)
class ContingencyRow:
    """One loss: `outcome` is "verified", "assignment only" (absorbed at depth `assign`) or
    the diagnostic code that stopped the replan; `folder` holds a verified replan."""

    drone: str
    before_sortie: int
    time: float
    left_over: int
    absorbed: bool
    remaining: int
    finish: float
    takers: tuple[str, ...]
    outcome: str
    robustness: float | None = None
    folder: str | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "drone": self.drone,
            "before_sortie": self.before_sortie,
            "time_s": self.time,
            "left_over": self.left_over,
            "absorbed": self.absorbed,
            "remaining": self.remaining,
            "finish_s": self.finish if self.absorbed else None,
            "taken_by": list(self.takers),
            "outcome": self.outcome,
            "robustness_m": self.robustness,
            "folder": self.folder,
        }


@dataclass(frozen=True, slots=True)
class ContingencyTable:
    mission: str
    horizon: float
    mode: ContingencyMode
    rows: tuple[ContingencyRow, ...]
    seconds: float

    @property
    def all_absorbed(self) -> bool:
        return all(r.absorbed for r in self.rows)

    def to_json(self) -> dict[str, Any]:
        """Deterministic (no timings)."""
        method = {
            ContingencyMode.REPLAN: "full replan (reassignment, trajectories, verification) "
            "of each loss, land_at_station at the boundary",
            ContingencyMode.ASSIGN: "assignment only (trajectories not solved), "
            "land_at_station at the boundary, other drones' plans kept",
        }[self.mode]
        return {
            "mission": self.mission,
            "horizon_s": self.horizon,
            "mode": self.mode.value,
            "method": method,
            "rows": [r.to_json() for r in self.rows],
            "all_absorbed": self.all_absorbed,
        }

    def text(self) -> str:
        head = (
            "drone",
            "lost before",
            "at (s)",
            "left",
            "absorbed",
            "finish (s)",
            "taken by",
            "robustness (m)",
        )
        lines = [head]
        for r in self.rows:
            lines.append(
                (
                    r.drone,
                    f"sortie {r.before_sortie}",
                    f"{r.time:g}",
                    str(r.left_over),
                    "yes"
                    if r.absorbed
                    else f"no ({r.remaining} remain)"
                    if r.outcome == "MC601"
                    else f"no ({r.outcome})",
                    f"{r.finish:g}" if r.absorbed else "-",
                    ", ".join(r.takers) or "-",
                    f"{r.robustness:.3f}" if r.robustness is not None else "-",
                )
            )
        widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
        depth = "full replans" if self.mode is ContingencyMode.REPLAN else "assignment only"
        out = [
            f"contingencies of {self.mission} (horizon {self.horizon:g} s; {depth})",
            "  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)).rstrip(),
            "  ".join("-" * w for w in widths),
        ]
        for row in lines[1:]:
            out.append("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
        return "\n".join(out) + "\n"


def losses(mission: Mission, plan: Plan) -> tuple[tuple[int, DroneFailure], ...]:
    """Every drone lost just before each of its sorties: (sortie index, event), in mission
    order, then time."""
    out: list[tuple[int, DroneFailure]] = []
    for d in mission.drones:
        sorties = next((p.sorties for p in plan.drones if p.drone == d.name), ())
        for k, s in enumerate(sorties):
            t = 0.0 if k == 0 else sorties[k - 1].land
            ev = DroneFailure(
                f"{d.name}_lost_before_{s.index}", t, d.name, FailureMode.LAND_AT_STATION
            )
            out.append((s.index, ev))
    return tuple(out)


_Task = tuple[
    Mission, Plan, Trajectory, int, DroneFailure, ContingencyMode, float | None, float, str
]


def _row(task: _Task) -> tuple[ContingencyRow, dict[str, bytes]]:
    """One row of the table, and the replan's files when it verified."""
    from missionc.replan.artefacts import replan_artefacts

    mission, plan, trajectory, index, ev, mode, reserve_delay, time_limit, tool_version = task
    full = mode is ContingencyMode.REPLAN
    applied = apply_event(mission, plan, trajectory, ev, reserve_delay=reserve_delay)
    left = len(applied.targets)  # the lost drone's (a wide replan may move more)
    applied, new = absorb(
        mission,
        trajectory,
        applied,
        reserve_delay=reserve_delay,
        time_limit=time_limit,
        partial=full,
        wide=full,
    )
    kept_finish = max((p.finish for p in applied.kept), default=0.0)
    row = ContingencyRow(
        drone=ev.drone,
        before_sortie=index,
        time=ev.time,
        left_over=left,
        absorbed=new.complete,
        remaining=len(new.unplaced),
        finish=max(kept_finish, new.finish),
        takers=tuple(sorted(n for n, ss in new.sorties if ss)),
        outcome="assignment only" if new.complete else "MC601",
    )
    if not (full and new.complete):
        return row, {}
    try:
        result = complete_replan(plan, trajectory, applied, new)
        files = replan_artefacts(result, tool_version=tool_version)
    except MissionError as exc:
        code = exc.diagnostics[0].code if exc.diagnostics else "error"
        return dataclasses.replace(row, absorbed=False, outcome=code), {}
    folder = f"{FOLDER}/{ev.name}"
    row = dataclasses.replace(
        row,
        outcome="verified",
        robustness=result.verdict.robustness,
        folder=folder,
        finish=result.plan.makespan,
    )
    return row, {f"{folder}/{rel}": data for rel, data in files.items()}


def contingencies(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    *,
    mode: ContingencyMode = ContingencyMode.REPLAN,
    jobs: int = 1,
    reserve_delay: float | None = None,
    time_limit: float = 10.0,
    tool_version: str = "",
) -> tuple[ContingencyTable, dict[str, bytes]]:
    """The table of the module docstring and the files of its verified replans (paths
    relative to the build folder). `jobs` > 1 runs the rows in that many processes."""
    t0 = time.perf_counter()
    tasks: Sequence[_Task] = [
        (mission, plan, trajectory, k, ev, mode, reserve_delay, time_limit, tool_version)
        for k, ev in losses(mission, plan)
    ]
    if jobs > 1 and len(tasks) > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        # spawn: the solvers of this process may hold threads a fork would copy half-way
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=min(jobs, len(tasks)), mp_context=ctx) as pool:
            done = list(pool.map(_row, tasks))
    else:
        done = [_row(t) for t in tasks]
    files: dict[str, bytes] = {}
    for _, f in done:
        files.update(f)
    table = ContingencyTable(
        mission.name,
        mission.timing.horizon,
        mode,
        tuple(r for r, _ in done),
        time.perf_counter() - t0,
    )
    return table, files
