"""Assignment stage: which drone installs which diverter, in which sortie, and when.

`assign(mission) -> Plan`; `plan_to_json(plan) -> dict` (canonical);
`milp_lp(mission) -> str` (the MIP over the generated columns, CPLEX LP text).
"""

from __future__ import annotations

from missionc.assign.export import milp_lp, plan_to_json
from missionc.assign.solve import solve
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan

__all__ = ["assign", "milp_lp", "plan_to_json"]


def assign(mission: Mission, *, time_limit: float | None = None, gap: float | None = None) -> Plan:
    """Mission IR → Plan IR. `time_limit` (s) and `gap` (relative) override
    `mission.solver`. Raises MissionError (MC301, MC302, MC303)."""
    return solve(mission, time_limit, gap)[0]
