"""Contingency table: every drone lost at every sortie boundary, and whether the fleet copes.

Input: a built Mission, Plan and Trajectory. Output: a `ContingencyTable`, one row per
(drone, boundary): the drone fails on the ground just before sortie k takes off (t = 0 for
the first sortie, else the landing of sortie k − 1) with LAND_AT_STATION; its left-over
targets are reassigned with `apply_event` + `absorb`, by default the narrow way only (the
other drones keep their plans and take more work after their last landing; `replan` would
next try pooling every sortie not yet started, which `wide=True` adds). Feasibility only:
the assignment is solved, the trajectories are not (a replan may still fail in the
trajectory stage, which the table does not show). A row says who takes over and when the
last sortie lands, or how many targets would remain. Text for the terminal, JSON for the
manifest.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from missionc.ir.mission import Event, EventKind, FailureMode, Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.apply import apply_event
from missionc.replan.core import absorb


@dataclass(frozen=True, slots=True)
class ContingencyRow:
    drone: str
    before_sortie: int
    time: float
    left_over: int
    absorbed: bool
    remaining: int
    finish: float
    takers: tuple[str, ...]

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
        }


@dataclass(frozen=True, slots=True)
class ContingencyTable:
    mission: str
    horizon: float
    rows: tuple[ContingencyRow, ...]
    seconds: float

    @property
    def all_absorbed(self) -> bool:
        return all(r.absorbed for r in self.rows)

    def to_json(self) -> dict[str, Any]:
        """Deterministic (no timings)."""
        return {
            "mission": self.mission,
            "horizon_s": self.horizon,
            "method": "assignment only (trajectories not solved), land_at_station at the "
            "boundary, other drones' plans kept",
            "rows": [r.to_json() for r in self.rows],
            "all_absorbed": self.all_absorbed,
        }

    def text(self) -> str:
        head = ("drone", "lost before", "at (s)", "left", "absorbed", "finish (s)", "taken by")
        lines = [head]
        for r in self.rows:
            lines.append(
                (
                    r.drone,
                    f"sortie {r.before_sortie}",
                    f"{r.time:g}",
                    str(r.left_over),
                    "yes" if r.absorbed else f"no ({r.remaining} remain)",
                    f"{r.finish:g}" if r.absorbed else "-",
                    ", ".join(r.takers) or "-",
                )
            )
        widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
        out = [
            f"contingencies of {self.mission} (horizon {self.horizon:g} s; assignment only)",
            "  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)).rstrip(),
            "  ".join("-" * w for w in widths),
        ]
        for row in lines[1:]:
            out.append("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
        return "\n".join(out) + "\n"


def contingencies(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    *,
    reserve_delay: float | None = None,
    time_limit: float = 10.0,
    partial: bool = False,
    wide: bool = False,
) -> ContingencyTable:
    """The table of the module docstring (drones in mission order, boundaries in time).
    Fast by default: only the narrow reassignment (other plans kept) and, for a failure not
    absorbed, all its left-over targets count as remaining. `partial` searches the best
    partial plan; `wide` also pools the sorties not yet started, as `replan` does (both
    can take minutes on a line)."""
    t0 = time.perf_counter()
    rows: list[ContingencyRow] = []
    for d in mission.drones:
        sorties = next((p.sorties for p in plan.drones if p.drone == d.name), ())
        for k, s in enumerate(sorties):
            t = 0.0 if k == 0 else sorties[k - 1].land
            ev = Event(
                f"{d.name}_lost_before_{k}",
                EventKind.DRONE_FAILURE,
                t,
                drone=d.name,
                mode=FailureMode.LAND_AT_STATION,
            )
            applied = apply_event(mission, plan, trajectory, ev, reserve_delay=reserve_delay)
            applied, new = absorb(
                mission,
                trajectory,
                applied,
                reserve_delay=reserve_delay,
                time_limit=time_limit,
                partial=partial,
                wide=wide,
            )
            kept_finish = max((p.finish for p in applied.kept), default=0.0)
            rows.append(
                ContingencyRow(
                    drone=d.name,
                    before_sortie=s.index,
                    time=t,
                    left_over=len(applied.targets),
                    absorbed=new.complete,
                    remaining=len(new.unplaced),
                    finish=max(kept_finish, new.finish),
                    takers=tuple(sorted(n for n, ss in new.sorties if ss)),
                )
            )
    return ContingencyTable(
        mission.name, mission.timing.horizon, tuple(rows), time.perf_counter() - t0
    )
