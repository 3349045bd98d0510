"""The missions of the assignment benchmark: generated lines and the three fixtures.

Input: nothing (`cases()`) or a case's name (`case(name)`). Output: `Case`s, each a
mission's name and text; `load(case)` its checked Mission; `describe(mission)` the
parameters the benchmark reports, read from the checked mission.

The generated missions are members 0 … N − 1 of seed `SEED` of the geometry sweep's
generator (`bench.sweep.mission_yaml`) drawn from wider ranges (`RANGES`): 1–6 spans along a
line straight or bending by up to 60° at each tower, one or (mostly) two shield wires, 1–4
stations on both sides, 2–8 drones (sometimes a reserve) of one capacity or each its own
(2–6), about half the drones available late in every other mission, horizons from tight to
generous, objective distance or makespan, and at most 100 diverters (150 in every sixth
mission, of 5–6 spans). The same index always gives the same text.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass
from pathlib import Path

from bench.sweep import Ranges, mission_yaml
from missionc.check.mission_file import load_mission, load_mission_text
from missionc.ir.mission import DroneRole, Mission

SEED = 16
N = 32
FIXTURES = Path(__file__).resolve().parent.parent / "fixtures"
FIXTURE_NAMES = ("paper_mockup", "line_1span", "line_10span")
RANGES = Ranges(
    spans=(1, 2, 3, 4, 5, 6),
    stations=(1, 2, 3, 3, 4, 4),
    wires=(1, 2, 2),
    max_targets=100,
    max_horizon=3600.0,
    mixed_capacity=True,
    ready=False,
    events=False,
    time_limit=30.0,
    prefix="assign",
)


@dataclass(frozen=True)
class Case:
    name: str
    text: str
    source: str
    """Where the text comes from: `generated` or the fixture's file name."""


def ranges(index: int) -> Ranges:
    """The ranges of generated mission `index`: one capacity for the fleet in every third,
    drones available late in every other, 5–6 spans and up to 150 diverters in every
    sixth."""
    large = index % 6 == 5
    return dataclasses.replace(
        RANGES,
        spans=(5, 6) if large else RANGES.spans,
        mixed_capacity=index % 3 != 2,
        ready=index % 2 == 1,
        max_targets=150 if large else RANGES.max_targets,
    )


def generated(index: int) -> Case:
    g = mission_yaml(SEED, index, ranges(index))
    return Case(g.name, g.text, "generated")


def fixture(name: str) -> Case:
    path = FIXTURES / f"{name}.yaml"
    return Case(name, path.read_text(encoding="utf-8"), path.name)


def cases() -> list[Case]:
    """The generated missions, then the fixtures."""
    return [generated(i) for i in range(N)] + [fixture(f) for f in FIXTURE_NAMES]


def case(name: str) -> Case:
    """The case called `name` (a generated mission's name or a fixture's stem)."""
    if name in FIXTURE_NAMES:
        return fixture(name)
    prefix = f"{RANGES.prefix}_{SEED}_"
    if name.startswith(prefix) and name.removeprefix(prefix).isdigit():
        index = int(name.removeprefix(prefix))
        if 0 <= index < N:
            return generated(index)
    raise KeyError(f"no assignment benchmark case `{name}`")


def load(c: Case) -> Mission:
    """The checked mission of a case (a fixture from its file, with the files it names)."""
    if c.source == "generated":
        return load_mission_text(c.text, f"{c.name}.yaml")
    return load_mission(FIXTURES / c.source)


def _bend(mission: Mission) -> float:
    """The largest turn of the line at a tower (degrees; 0 without a line)."""
    if mission.powerline is None:
        return 0.0
    bases = [t.base for t in mission.powerline.towers]
    heads = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in itertools.pairwise(bases)]
    turns = [abs((b - a + math.pi) % (2 * math.pi) - math.pi) for a, b in itertools.pairwise(heads)]
    return round(math.degrees(max(turns, default=0.0)), 1)


def describe(mission: Mission) -> dict[str, object]:
    """What the benchmark table says of a mission: spans, largest bend (°), shield wires,
    stations, drones, their capacities, reserves and ready times (s), horizon (s),
    objective and diverters."""
    line = mission.powerline
    drones = mission.drones
    spans = 0 if line is None else len(line.towers) - 1
    shield = 0 if line is None else sum(1 for w in line.wires if not w.phase)
    return {
        "spans": spans,
        "bend_deg": _bend(mission),
        "wires": shield // max(1, spans),
        "stations": len(mission.stations),
        "drones": len(drones),
        "capacities": ",".join(str(d.capacity) for d in drones),
        "reserves": sum(1 for d in drones if d.role is DroneRole.RESERVE),
        "ready_s": ",".join(f"{d.available_from:g}" for d in drones if d.available_from > 0),
        "horizon_s": mission.timing.horizon,
        "objective": mission.objective.kind.value,
        "targets": len(mission.targets),
        "time_limit_s": mission.solver.assign_time_limit,
    }
