"""Why the assignment has no plan: MC301 with a proof, or MC303 without one.

Input: the Mission, its `Geometry` and pool, the stage's last outcome and the wall-clock
limit used. Output: nothing; raises MissionError with
- MC301 when no plan can fit the horizon: the least makespan of every plan is bounded from
  below above the horizon ("no plan can finish before X s"), with the quickest plan the
  heuristic finds without a horizon ("the best plan found needs Y s");
- MC303 when no plan was found but none is proven impossible, with the same figures and the
  limit that stopped the search.
"""

from __future__ import annotations

import dataclasses
import time
from typing import NoReturn

from missionc.assign.bounds import makespan_bound
from missionc.assign.incumbent import drone_finish, fleet, heuristic, makespan
from missionc.assign.trips import Geometry, TripPool
from missionc.diagnostics import DiagnosticSink
from missionc.ir.mission import Mission, ObjectiveKind

RELAXED_SECONDS = 30.0
"""Safety net of the searches run to explain a missing plan."""


def no_plan(
    mission: Mission, geo: Geometry, pool: TripPool, proven: bool, limit: float, limited: bool
) -> NoReturn:
    """Raise the diagnostic that says why there is no plan (see the module docstring).
    `proven`: the master proved that none fits; `limited`: the wall-clock limit `limit` (s)
    stopped a search."""
    sink = DiagnosticSink()
    period = mission.timing.period
    deadline = time.monotonic() + RELAXED_SECONDS
    drones = fleet(mission, reserves=True)
    relaxed = dataclasses.replace(geo, horizon=geo.horizon * 50 + 10_000)
    routes = heuristic(mission, relaxed, drones, deadline, objective=ObjectiveKind.MAKESPAN)
    need = makespan(relaxed, routes) if routes is not None else None
    if need is not None:
        within = dataclasses.replace(geo, horizon=max(need, geo.horizon))
        lower = makespan_bound(mission, within, pool, True, deadline)
    else:
        lower = makespan_bound(mission, relaxed, pool, True, deadline)
    notes: list[str] = []
    span = mission.span
    found = ""
    if routes is not None and need is not None:
        worst = max(
            range(len(mission.drones)), key=lambda d: (drone_finish(relaxed, routes, d), -d)
        )
        drone = mission.drones[worst]
        over = need * period - mission.timing.horizon
        found = (
            f"; the best plan found needs {need * period:g} s ({over:g} s too long), "
            f"drone `{drone.name}` finishes last"
        )
        span = drone.span
        wait = int(geo.ready[worst]) * period
        if wait:
            notes.append(f"drone `{drone.name}` takes off no earlier than {wait:g} s")
    far = _farthest_target(mission, geo)
    if far is not None:
        notes.append(f"the farthest target from any station is `{far}`")
    horizon = mission.timing.horizon
    bound = f"no plan can finish before {lower * period:g} s (lower bound)"
    if proven or lower > geo.horizon:
        why = bound
        if lower <= geo.horizon:
            why = "the solver proved it over every possible sortie"
            notes.append(bound)
        sink.error(
            "MC301",
            f"no assignment fits the horizon of {horizon:g} s: {why}{found}",
            span,
            hint="raise timing.horizon, add drones or stations, or raise the capacity",
            notes=tuple(notes),
        )
    else:
        stop = f"its wall-clock limit of {limit:g} s" if limited else "its work limits"
        sink.error(
            "MC303",
            f"the assignment found no plan within the horizon of {horizon:g} s before {stop}"
            f"{found}; {bound}, so a plan within the horizon may exist",
            span,
            hint="raise solver.assignment.time_limit, or the horizon",
            notes=tuple(notes),
        )
    sink.check()
    raise AssertionError("unreachable: an error was reported")


def _farthest_target(mission: Mission, geo: Geometry) -> str | None:
    """The target whose quickest round trip from a station is the longest."""
    if not mission.targets or not mission.drones:
        return None
    best = max(
        range(len(mission.targets)),
        key=lambda j: (
            min(
                int(geo.t_st[d][s, j]) + int(geo.t_tn[d][j, s])
                for d in range(len(mission.drones))
                for s in range(geo.n_stations)
            ),
            mission.targets[j].name,
        ),
    )
    return mission.targets[best].name
