"""Assignment benchmark: straight lines of 1, 2, 4 and 10 spans (28 … 280 targets).

For each line: time to proven optimality (or the gap at the time limit) of the total-
distance assignment, and the ratio of our distance to the best PyVRP (multi-trip with
reload depots) solution found in the same time on the same integer-centimetre distances.
Writes bench/results/assign.json and assign.md.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from bench.straight_line import straight_line_yaml
from missionc.assign.solve import solve
from missionc.assign.trips import geometry
from missionc.check.mission_file import load_mission_text
from missionc.ir.mission import Mission

RESULTS = Path(__file__).resolve().parent / "results"
SPANS = (1, 2, 4, 10)
TIME_LIMIT = 60.0


def line_yaml(spans: int, *, drones_per_station: int = 2, horizon_h: float = 4.0) -> str:
    """A straight line of `spans` spans (bench/straight_line.py), a station every two spans,
    objective total distance."""
    n_st = max(1, (spans + 1) // 2)
    xs = [min(300 * (2 * k + 1), 300 * spans - 150) for k in range(n_st)]
    return straight_line_yaml(
        f"line_{spans}span_bench",
        spans,
        xs,
        drones_per_station=drones_per_station,
        horizon=f"{horizon_h} h",
        objective="{kind: distance}",
    )


def line_mission(spans: int) -> Mission:
    return load_mission_text(line_yaml(spans), f"<bench line {spans}>")


def pyvrp_distance(mission: Mission, seconds: float) -> tuple[float | None, bool]:
    """Best total distance (m) PyVRP finds in `seconds` on the same centre-to-centre
    distances (integer centimetres), drones as vehicles with reloads at every station."""
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime

    geo = geometry(mission)
    model = Model()
    d_loc = [model.add_location(x=0, y=0, name=s.name) for s in mission.stations]
    c_loc = [model.add_location(x=0, y=0, name=t.name) for t in mission.targets]
    depots = [
        model.add_depot(loc, name=s.name) for loc, s in zip(d_loc, mission.stations, strict=True)
    ]
    for loc, t in zip(c_loc, mission.targets, strict=True):
        model.add_client(loc, delivery=[1], name=t.name)
    index = {s.name: k for k, s in enumerate(mission.stations)}
    for s_name in sorted({d.start for d in mission.drones}):
        group = [d for d in mission.drones if d.start == s_name]
        model.add_vehicle_type(
            num_available=len(group),
            capacity=[group[0].capacity],
            start_depot=depots[index[s_name]],
            end_depot=depots[index[group[0].home]],
            reload_depots=depots,
        )

    def cm(x: float) -> int:
        return round(100 * x)

    for a, da in enumerate(d_loc):
        for b, db in enumerate(d_loc):
            model.add_edge(da, db, cm(geo.sn[a, b]) if a != b else 0)
        for j, c in enumerate(c_loc):
            model.add_edge(da, c, cm(geo.st[a, j]))
            model.add_edge(c, da, cm(geo.tn[j, a]))
    for i, ci in enumerate(c_loc):
        for j, cj in enumerate(c_loc):
            if i != j:
                model.add_edge(ci, cj, cm(geo.tt[i, j]))
    res = model.solve(stop=MaxRuntime(seconds), seed=0, display=False)
    best = res.best
    if not best.is_feasible():
        return None, False
    return best.distance() / 100.0, True


def main() -> None:
    rows = []
    for spans in SPANS:
        mission = line_mission(spans)
        t0 = time.perf_counter()
        plan, out = solve(mission, time_limit=TIME_LIMIT, gap=1e-6)
        ours_s = time.perf_counter() - t0
        theirs, feasible = pyvrp_distance(mission, max(1.0, ours_s))
        rows.append(
            {
                "spans": spans,
                "targets": len(mission.targets),
                "drones": len(mission.drones),
                "stations": len(mission.stations),
                "seconds": round(ours_s, 2),
                "status": plan.status.value,
                "objective_m": round(plan.objective, 3),
                "bound_m": round(plan.bound, 3),
                "gap": round(plan.gap, 6),
                "method": out.method,
                "columns": out.n_columns,
                "pyvrp_m": None if theirs is None else round(theirs, 3),
                "pyvrp_feasible": feasible,
                "ratio_to_pyvrp": None if theirs is None else round(plan.objective / theirs, 5),
            }
        )
        print(rows[-1], flush=True)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "assign.json").write_text(json.dumps(rows, indent=2, sort_keys=True) + "\n")
    head = "| targets | drones | stations | s | status | distance m | bound m | gap | PyVRP m |"
    lines = [head + " ratio |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['targets']} | {r['drones']} | {r['stations']} | {r['seconds']} | "
            f"{r['status']} | {r['objective_m']} | {r['bound_m']} | {r['gap']} | "
            f"{r['pyvrp_m']} | {r['ratio_to_pyvrp']} |"
        )
    (RESULTS / "assign.md").write_text(
        "# Assignment: total distance on straight lines\n\n"
        f"Time limit {TIME_LIMIT:g} s; PyVRP gets the same wall time as our solve.\n\n"
        + "\n".join(lines)
        + "\n"
    )


if __name__ == "__main__":
    main()
