"""The exact state of a build: the Plan IR and the Trajectory IR as JSON with exact floats.

Input: a Plan and a Trajectory. Output: the bytes of `state/plan.json` and
`state/trajectory.json` (valid against `schemas/plan-state.schema.json` and
`schemas/trajectory-state.schema.json`), which `missionc.statefiles.read` reads back so that
`plan_from_data(json.loads(plan_state(p))) == p` holds exactly.

Unlike `--emit-ir` (canonical JSON rounded to 6 decimals, for people and diffs), every float
is written as Python's shortest round-trip `repr` (platform independent), an int stays an
int, and ±inf and NaN become the strings "Infinity", "-Infinity" and "NaN" (only where the
IR may hold them: the solver's objective, bound and gap). Keys are sorted; a list of
scalars (a position, a velocity) is one line, so the trajectory is one line per waypoint.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence

from missionc.ir.plan import Plan
from missionc.ir.plan_json import sortie_json
from missionc.ir.trajectory import Trajectory

STATE_PLAN = "state/plan.json"
STATE_TRAJECTORY = "state/trajectory.json"
STATE_SCHEMA_VERSION = "1.0.0"

Json = dict[str, object]


def special(x: float) -> float | str:
    """A float for JSON: itself when finite, else "Infinity", "-Infinity" or "NaN"."""
    if math.isfinite(x):
        return x
    if math.isnan(x):
        return "NaN"
    return "Infinity" if x > 0 else "-Infinity"


def plan_data(plan: Plan) -> Json:
    """The plan as JSON-ready data (the inverse of `missionc.statefiles.read.plan_from_data`)."""
    return {
        "schema_version": STATE_SCHEMA_VERSION,
        "mission": plan.mission,
        "objective_kind": plan.objective_kind.value,
        "objective": special(plan.objective),
        "bound": special(plan.bound),
        "candidate_bound": special(plan.candidate_bound),
        "gap": special(plan.gap),
        "status": plan.status.value,
        "total_distance": special(plan.total_distance),
        "makespan": special(plan.makespan),
        "drones": [
            {
                "drone": p.drone,
                "start_station": p.start_station,
                "final_station": p.final_station,
                "sorties": [{"drone": s.drone, **sortie_json(s)} for s in p.sorties],
            }
            for p in plan.drones
        ],
    }


def trajectory_data(trajectory: Trajectory) -> Json:
    """The trajectory as JSON-ready data (the inverse of `trajectory_from_data`)."""
    return {
        "schema_version": STATE_SCHEMA_VERSION,
        "mission": trajectory.mission,
        "period": trajectory.period,
        "formulation": trajectory.formulation,
        "drones": [
            {
                "drone": d.drone,
                "positions": [list(p) for p in d.positions],
                "velocities": [list(v) for v in d.velocities],
            }
            for d in trajectory.drones
        ],
        "reports": [
            {
                "name": r.name,
                "status": r.status,
                "success": r.success,
                "iterations": r.iterations,
                "objective": special(r.objective),
            }
            for r in trajectory.reports
        ],
    }


def _scalar(value: object) -> str:
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, int):
        return str(int(value))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"cannot write a non-finite number exactly: {value!r}")
        return float.__repr__(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    raise TypeError(f"cannot write {type(value).__name__} as exact JSON")


def _is_scalar(value: object) -> bool:
    return not isinstance(value, Mapping | list | tuple)


def _encode(value: object, out: list[str], level: int) -> None:
    pad = "\n" + "  " * (level + 1)
    if isinstance(value, Mapping):
        if not value:
            out.append("{}")
            return
        if any(not isinstance(k, str) for k in value):
            raise TypeError("exact JSON objects need string keys")
        out.append("{")
        for i, key in enumerate(sorted(value)):
            out.append(("," if i else "") + pad + json.dumps(key, ensure_ascii=False) + ": ")
            _encode(value[key], out, level + 1)
        out.append("\n" + "  " * level + "}")
    elif isinstance(value, Sequence) and not isinstance(value, str):
        if not value:
            out.append("[]")
        elif all(_is_scalar(x) for x in value):
            out.append("[" + ", ".join(_scalar(x) for x in value) + "]")
        else:
            out.append("[")
            for i, item in enumerate(value):
                out.append(("," if i else "") + pad)
                _encode(item, out, level + 1)
            out.append("\n" + "  " * level + "]")
    else:
        out.append(_scalar(value))


def exact_json(value: object) -> bytes:
    """UTF-8 JSON of `value` with exact floats, sorted keys, two-space indent, lists of
    scalars on one line, a final newline. Same value, same bytes."""
    out: list[str] = []
    _encode(value, out, 0)
    out.append("\n")
    return "".join(out).encode("utf-8")


def plan_state(plan: Plan) -> bytes:
    """The bytes of `state/plan.json`."""
    return exact_json(plan_data(plan))


def trajectory_state(trajectory: Trajectory) -> bytes:
    """The bytes of `state/trajectory.json`."""
    return exact_json(trajectory_data(trajectory))


def state_files(plan: Plan, trajectory: Trajectory) -> dict[str, bytes]:
    """{STATE_PLAN: ..., STATE_TRAJECTORY: ...}: what a build writes for replanning."""
    return {STATE_PLAN: plan_state(plan), STATE_TRAJECTORY: trajectory_state(trajectory)}
