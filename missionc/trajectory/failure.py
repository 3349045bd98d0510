"""What an MC404 says: where the trajectory falls short of ε, and whose fault it is.

Input: the mission, the plan, a group's solution that failed (IPOPT's report, ρ and the
labels of its tightest margins) and the group's dense positions. Output: the MC404
diagnostic, naming
- where: the hold at a target, or the leg between two of the plan's stops (take-off,
  targets, landing), with its times and sortie, found from the time of the tightest margin;
- whose fault: the plan's when IPOPT finds the hard rows infeasible (ρ is free, so only the
  drone's limits, pins and columns in the plan's times can be); the solver's when IPOPT did
  not converge otherwise; the geometry's when a hold box at that place leaves less than ε
  of room (`missionc.check.feasibility.hold_room`, the bound
  `missionc check` tests); otherwise the trajectory's: the geometry leaves room at the
  leg's ends, and the optimiser found no path that keeps ε in the time the plan gives.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.check.feasibility import ObstacleIndex, hold_room
from missionc.diagnostics import Diagnostic
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan, Sortie
from missionc.ir.solid import outside_margin
from missionc.ir.span import Span
from missionc.trajectory.epigraph import GroupSolution
from missionc.vehicle.autopilot_path import autopilot_margin

FloatArray = NDArray[np.float64]

INFEASIBLE = ("Infeasible_Problem_Detected",)
"""IPOPT's statuses that mean the NLP's hard rows (ρ is free) cannot all hold."""


@dataclass(frozen=True, slots=True)
class Place:
    """Where a drone is at a time of its plan: `what` for people, the targets at either
    end (a hold has one), the sortie."""

    what: str
    targets: tuple[str, ...]
    sortie: int | None


def place(plan: Plan, drone: str, t: float) -> Place:
    """The hold or the leg of `drone`'s plan at time t."""
    dp = next((p for p in plan.drones if p.drone == drone), None)
    for s in dp.sorties if dp else ():
        if s.takeoff - 1e-9 <= t <= s.land + 1e-9:
            return _in_sortie(s, t)
    return Place(f"on the ground (t = {t:.1f} s)", (), None)


def _in_sortie(s: Sortie, t: float) -> Place:
    stops: list[tuple[str, str | None, float, float]] = [
        (f"take-off at `{s.start_station}`", None, s.takeoff, s.takeoff)
    ]
    stops += [(f"`{v.target}`", v.target, v.start, v.end) for v in s.visits]
    stops.append((f"landing at `{s.end_station}`", None, s.land, s.land))
    for name, target, a, b in stops:
        if target is not None and a - 1e-9 <= t <= b + 1e-9:
            return Place(
                f"the hold at {name} ({a:g}–{b:g} s, sortie {s.index})", (target,), s.index
            )
    for (n0, q0, _a0, b0), (n1, q1, a1, _b1) in itertools.pairwise(stops):
        if b0 - 1e-9 <= t <= a1 + 1e-9:
            ends = tuple(q for q in (q0, q1) if q is not None)
            return Place(
                f"the leg from {n0} to {n1} ({b0:g}–{a1:g} s, sortie {s.index})", ends, s.index
            )
    return Place(f"sortie {s.index}", (), s.index)


def _worst_time(
    mission: Mission, label: str, dense: Mapping[str, FloatArray]
) -> tuple[str, float] | None:
    """(drone, time) of the smallest margin named by a bottleneck label, when it has one."""
    ts = mission.timing.sample_period
    names = re.findall(r"`([^`]+)`", label)
    if label.startswith("clearance of") and len(names) == 2 and names[0] in dense:
        ob = next((o for o in mission.obstacles if o.name == names[1]), None)
        if ob is not None:
            k = int(np.argmin(outside_margin(ob.solid, dense[names[0]])))
            return names[0], k * ts
    if label.startswith("separation of") and len(names) == 2 and set(names) <= set(dense):
        k = int(np.argmin(np.linalg.norm(dense[names[0]] - dense[names[1]], axis=1)))
        return names[0], k * ts
    m = re.search(r"held by `([^`]+)` \(sortie \d+\) over \[([-\d.e+]+), ([-\d.e+]+)\] s", label)
    if m:
        return m.group(1), (float(m.group(2)) + float(m.group(3))) / 2
    return None


def _fault(mission: Mission, sol: GroupSolution, where: Place | None) -> str:
    """Whose fault: the solver's, the geometry's, or the trajectory's (module docstring)."""
    if sol.report.status in INFEASIBLE:
        return (
            "the plan is at fault: no trajectory keeps the drone's limits, its pins and its "
            "take-off and landing columns in the times the plan gives"
        )
    if not sol.report.success:
        return "the solver is at fault: it did not converge"
    eps, tol = mission.safety.epsilon, autopilot_margin(mission)
    if where is None or not where.targets:
        return (
            "the geometry is not known to be at fault: the optimiser found no trajectory that "
            "keeps ε"
        )
    index = ObstacleIndex(mission.obstacles)
    rooms = []
    for name in where.targets:
        room = hold_room(mission.target(name).box, mission.workspace, index, tol)
        if room.high < eps:
            return (
                f"the geometry is at fault: the hold box of `{name}` leaves at most "
                f"{room.high:.3f} m ({room.limit} limits it)"
            )
        rooms.append(f"`{name}` {room.low:.2f} m")
    return (
        "not the geometry of the holds (room " + ", ".join(rooms) + "): the optimiser found no "
        "trajectory that keeps ε in the time the plan gives"
    )


def failure(
    mission: Mission, plan: Plan, sol: GroupSolution, dense: Mapping[str, FloatArray], why: str
) -> Diagnostic:
    """The MC404 of a failed group (see the module docstring)."""
    cause = "; ".join(sol.bottleneck) if sol.bottleneck else "no margin identified"
    where: Place | None = None
    for label in sol.bottleneck:
        hit = _worst_time(mission, label, dense)
        if hit is not None:
            where = place(plan, hit[0], hit[1])
            break
    span: Span | None = None
    regions: list[tuple[str, Span]] = [(r.name, r.span) for r in mission.targets]
    regions += [(r.name, r.span) for r in mission.stations]
    regions += [(r.name, r.span) for r in mission.obstacles]
    for label in sol.bottleneck:
        span = next((s for name, s in regions if f"`{name}`" in label), None)
        if span is not None:
            break
    if span is None:
        span = mission.drone(sol.drones[0]).span
    at = f" at {where.what}" if where else ""
    return Diagnostic(
        "MC404",
        f"trajectory optimisation of {', '.join(f'`{d}`' for d in sol.drones)} failed{at}: "
        f"{why}; tightest: {cause}; {_fault(mission, sol, where)}",
        span,
        hint="give the plan more time for the named leg or hold (slower schedule, larger "
        "boxes), lower ε, or move the named drones or obstacle apart; separation, obstacle "
        "and workspace margins include room for export.path_tolerance",
        notes=(f"IPOPT status {sol.report.status} after {sol.report.iterations} iterations",),
    )
