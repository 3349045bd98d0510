"""A readable summary of a checked mission (what `missionc check` prints).

Input: Mission IR. Output: text lines: fleet, targets, stations, obstacles, horizon, payload.
"""

from __future__ import annotations

import math
from collections import Counter

from missionc.ir.mission import DroneRole, Mission


def summarise(m: Mission) -> str:
    active = [d for d in m.drones if d.role is DroneRole.ACTIVE]
    reserve = [d for d in m.drones if d.role is DroneRole.RESERVE]
    kinds = Counter(o.kind.value for o in m.obstacles)
    per_round = sum(d.capacity for d in active)
    rounds = math.ceil(len(m.targets) / per_round) if per_round else 0
    lines = [
        f"mission {m.name} ({m.source_file})",
        f"  drones      {len(active)} active"
        + (f", {len(reserve)} reserve" if reserve else "")
        + ": "
        + ", ".join(f"{d.name}@{d.start} cap {d.capacity}" for d in m.drones),
        f"  targets     {len(m.targets)}",
        f"  stations    {len(m.stations)}: " + ", ".join(s.name for s in m.stations),
        f"  obstacles   {len(m.obstacles)}"
        + (" (" + ", ".join(f"{n} {k}" for k, n in sorted(kinds.items())) + ")" if kinds else ""),
        f"  horizon     {m.timing.horizon:g} s; install {m.timing.t_install:g} s, refill "
        f"{m.timing.t_refill:g} s, period {m.timing.period:g} s, "
        f"sample {m.timing.sample_period:g} s",
        f"  payload     {per_round} diverters per round of the active fleet for {len(m.targets)} "
        f"targets: at least {rounds} round(s), {max(rounds - 1, 0)} refill(s)",
        f"  safety      separation {m.safety.separation:g} m, epsilon {m.safety.epsilon:g} m",
        f"  objective   {m.objective.kind.value}, energy weight {m.objective.energy_weight:g}",
    ]
    if m.requirements:
        lines.append("  requirements " + ", ".join(r.name for r in m.requirements))
    if m.events:
        lines.append("  events      " + ", ".join(f"{e.name} ({e.kind})" for e in m.events))
    return "\n".join(lines)
