"""Dumps of the assignment stage: the canonical JSON of a Plan, and the MIP as LP text.

Input: a Plan (or a Mission for the MIP). Output: a dict with sorted keys and floats
rounded to `DECIMALS` (for `--emit-ir plan`), or CPLEX LP text (for `--emit-ir milp`).
"""

from __future__ import annotations

import os
import tempfile

from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.plan_json import sortie_json

DECIMALS = 6

Json = dict[str, object]


def _f(x: float) -> float:
    v = round(float(x), DECIMALS)
    return 0.0 if v == 0 else v


def _sorted(d: Json) -> Json:
    return {k: d[k] for k in sorted(d)}


def _rounded(value: object) -> object:
    """`value` with every float rounded to `DECIMALS` and every dict's keys sorted."""
    if isinstance(value, float):
        return _f(value)
    if isinstance(value, dict):
        return {k: _rounded(value[k]) for k in sorted(value)}
    if isinstance(value, list):
        return [_rounded(x) for x in value]
    return value


def plan_to_json(plan: Plan) -> Json:
    """Canonical dict of a plan: same plan, same bytes under json.dumps(sort_keys=True)."""
    drones = []
    for p in plan.drones:
        sorties = [_rounded(sortie_json(s)) for s in p.sorties]
        drones.append(
            _sorted(
                {
                    "drone": p.drone,
                    "start_station": p.start_station,
                    "final_station": p.final_station,
                    "finish": _f(p.finish),
                    "length": _f(p.length),
                    "sorties": sorties,
                }
            )
        )
    return _sorted(
        {
            "mission": plan.mission,
            "objective_kind": plan.objective_kind.value,
            "objective": _f(plan.objective),
            "bound": _f(plan.bound),
            "candidate_bound": _f(plan.candidate_bound),
            "gap": _f(plan.gap),
            "status": plan.status.value,
            "total_distance": _f(plan.total_distance),
            "makespan": _f(plan.makespan),
            "drones": drones,
        }
    )


def milp_lp(mission: Mission) -> str:
    """The assignment MIP over the columns generated for `mission`, as CPLEX LP text
    (variables x[k] are (trip, drone) pairs; rows follow `missionc.assign.columns`)."""
    from missionc.assign.columns import with_ferries
    from missionc.assign.master import build_mip, column_generation
    from missionc.assign.solve import layout
    from missionc.assign.trips import geometry, trip_pool

    geo = geometry(mission)
    pool = with_ferries(trip_pool(mission, geo), geo)
    lay = layout(mission, geo, pool, reserves=False)
    pairs = column_generation(lay)[0]
    mip = build_mip(lay, pairs)
    fd, path = tempfile.mkstemp(suffix=".lp")
    os.close(fd)
    try:
        mip.model.write(path, format="lp", io_options={"symbolic_solver_labels": True})
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    finally:
        os.unlink(path)
