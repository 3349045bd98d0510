"""Reading the Plan IR and the Trajectory IR back from the JSON `missionc.statefiles.write`
writes.

Input: parsed JSON data (and, to check it belongs there, the Mission). Output: the frozen
Plan or Trajectory, equal (`==`) to the one that was written. Data of the wrong shape (see
`schemas/plan-state.schema.json` and `schemas/trajectory-state.schema.json`), values the IR
rejects, or data of another mission (its name, an unknown drone, station or target, another
period or number of waypoints) raise MissionError with one MC606 diagnostic.
"""

from __future__ import annotations

import functools
import json
from typing import Any

import jsonschema
import jsonschema.exceptions

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Mission, ObjectiveKind, Vec3
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.ir.trajectory import DroneTrajectory, SolverReport, Trajectory
from missionc.resources import SCHEMA_DIR
from missionc.vehicle.clock import nearest_index

PLAN_SCHEMA = "plan-state.schema.json"
TRAJECTORY_SCHEMA = "trajectory-state.schema.json"

_HINT = "build again (`missionc build MISSION -o DIR`) before replanning"
_SPECIAL = {"Infinity": float("inf"), "-Infinity": float("-inf"), "NaN": float("nan")}


class _Bad(Exception):
    """A problem with the data, turned into MC606 by the public functions."""


def _fail(where: str, problem: str) -> MissionError:
    return MissionError([Diagnostic("MC606", f"`{where}`: {problem}", None, _HINT)])


@functools.cache
def _validator(name: str) -> jsonschema.protocols.Validator:
    schema = json.loads((SCHEMA_DIR / name).read_text(encoding="utf-8"))
    return jsonschema.Draft202012Validator(schema)


def _check_shape(data: Any, schema: str) -> None:
    error = jsonschema.exceptions.best_match(_validator(schema).iter_errors(data))
    if error is not None:
        at = "/".join(str(p) for p in error.absolute_path) or "the top level"
        raise _Bad(f"malformed at {at}: {error.message}")


def _num(x: Any) -> float:
    """A JSON number as it was written (an int stays an int), or a special string's float."""
    return _SPECIAL[x] if isinstance(x, str) else x  # type: ignore[no-any-return]


def _vec(x: list[Any]) -> Vec3:
    return (x[0], x[1], x[2])


def _known(kind: str, name: str, names: set[str]) -> None:
    if name not in names:
        raise _Bad(f"unknown {kind} `{name}` (not in the mission)")


def _plan(data: dict[str, Any]) -> Plan:
    drones = tuple(
        DronePlan(
            drone=p["drone"],
            start_station=p["start_station"],
            final_station=p["final_station"],
            sorties=tuple(
                Sortie(
                    drone=s["drone"],
                    index=s["index"],
                    start_station=s["start_station"],
                    end_station=s["end_station"],
                    takeoff=s["takeoff"],
                    land=s["land"],
                    refill_end=s["refill_end"],
                    visits=tuple(Visit(v["target"], v["start"], v["end"]) for v in s["visits"]),
                    length=s["length"],
                )
                for s in p["sorties"]
            ),
        )
        for p in data["drones"]
    )
    return Plan(
        mission=data["mission"],
        objective_kind=ObjectiveKind(data["objective_kind"]),
        objective=_num(data["objective"]),
        bound=_num(data["bound"]),
        gap=_num(data["gap"]),
        status=SolveStatus(data["status"]),
        drones=drones,
        total_distance=_num(data["total_distance"]),
        makespan=_num(data["makespan"]),
        candidate_bound=_num(data.get("candidate_bound", data["bound"])),
    )


def _check_plan(plan: Plan, mission: Mission) -> None:
    if plan.mission != mission.name:
        raise _Bad(f"it is the plan of mission `{plan.mission}`, not `{mission.name}`")
    drones = {d.name for d in mission.drones}
    stations = {s.name for s in mission.stations} | {h.name for h in mission.homes}
    targets = {t.name for t in mission.targets}
    seen: set[str] = set()
    for p in plan.drones:
        _known("drone", p.drone, drones)
        if p.drone in seen:
            raise _Bad(f"drone `{p.drone}` has two plans")
        seen.add(p.drone)
        for name in (p.start_station, p.final_station):
            _known("station", name, stations)
        for s in p.sorties:
            if s.drone != p.drone:
                raise _Bad(f"sortie {s.drone}#{s.index} is in the plan of `{p.drone}`")
            for name in (s.start_station, s.end_station):
                _known("station", name, stations)
            for v in s.visits:
                _known("target", v.target, targets)


def _trajectory(data: dict[str, Any]) -> Trajectory:
    return Trajectory(
        mission=data["mission"],
        period=data["period"],
        drones=tuple(
            DroneTrajectory(
                drone=d["drone"],
                positions=tuple(_vec(x) for x in d["positions"]),
                velocities=tuple(_vec(x) for x in d["velocities"]),
            )
            for d in data["drones"]
        ),
        formulation=data["formulation"],
        reports=tuple(
            SolverReport(
                name=r["name"],
                status=r["status"],
                success=r["success"],
                iterations=r["iterations"],
                objective=_num(r["objective"]),
            )
            for r in data["reports"]
        ),
    )


def _check_trajectory(trajectory: Trajectory, mission: Mission) -> None:
    if trajectory.mission != mission.name:
        raise _Bad(f"it is the trajectory of mission `{trajectory.mission}`, not `{mission.name}`")
    timing = mission.timing
    if trajectory.period != timing.period:
        raise _Bad(f"its period is {trajectory.period} s, the mission's {timing.period} s")
    waypoints = nearest_index(timing.horizon, timing.period) + 1
    drones = {d.name for d in mission.drones}
    seen: set[str] = set()
    for d in trajectory.drones:
        _known("drone", d.drone, drones)
        if d.drone in seen:
            raise _Bad(f"drone `{d.drone}` has two trajectories")
        seen.add(d.drone)
        if len(d.positions) != waypoints:
            raise _Bad(
                f"drone `{d.drone}` has {len(d.positions)} waypoints, the mission's horizon "
                f"{timing.horizon} s at {timing.period} s needs {waypoints}"
            )
    if seen != drones:
        raise _Bad(f"no trajectory for drone(s) {', '.join(sorted(drones - seen))}")


def plan_from_data(data: object, mission: Mission | None = None, *, where: str = "plan") -> Plan:
    """The Plan written as `missionc.statefiles.write.plan_data(plan)`; with `mission`, also
    checked to be a plan of that mission. `where` names the data in the MC606 message (e.g.
    its file)."""
    try:
        _check_shape(data, PLAN_SCHEMA)
        assert isinstance(data, dict)
        plan = _plan(data)
        if mission is not None:
            _check_plan(plan, mission)
    except _Bad as exc:
        raise _fail(where, str(exc)) from None
    except ValueError as exc:  # a value the IR rejects (times out of order)
        raise _fail(where, f"not a valid plan ({exc})") from None
    return plan


def trajectory_from_data(
    data: object,
    mission: Mission | None = None,
    plan: Plan | None = None,
    *,
    where: str = "trajectory",
) -> Trajectory:
    """The Trajectory written as `trajectory_data(trajectory)`; with `mission`, also checked to
    be a trajectory of that mission (its name, drones, period and number of waypoints); with
    `plan`, to cover the drones of that plan."""
    try:
        _check_shape(data, TRAJECTORY_SCHEMA)
        assert isinstance(data, dict)
        trajectory = _trajectory(data)
        if mission is not None:
            _check_trajectory(trajectory, mission)
        if plan is not None:
            missing = {p.drone for p in plan.drones} - {d.drone for d in trajectory.drones}
            if missing:
                raise _Bad(f"no trajectory for planned drone(s) {', '.join(sorted(missing))}")
    except _Bad as exc:
        raise _fail(where, str(exc)) from None
    except ValueError as exc:  # positions and velocities of different lengths
        raise _fail(where, f"not a valid trajectory ({exc})") from None
    return trajectory
