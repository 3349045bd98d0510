"""`available_from` in the mission file: a time quantity, 0 or more and before the horizon
(else MC208 at the value)."""

from __future__ import annotations

import pytest

from missionc.check.mission_file import load_mission_text
from missionc.diagnostics import MissionError

BASE = """\
mission: small
origin: {{lat: 50.0, lon: 4.0, alt: 10.0}}
workspace: {{min: [-10, -20, 0], max: [40, 10, 20]}}
stations:
  - {{name: rs1, min: [0, -15, 0], max: [4, -11, 1]}}
targets:
  - {{name: t1, min: [5, -0.5, 9.5], max: [6, 0.5, 10.5]}}
drones:
  - {{name: d1, start: rs1, capacity: 2, max_velocity: 2, max_acceleration: 1}}
  - {{name: d2, start: rs1, capacity: 2, max_velocity: 2, max_acceleration: 1,
     pad: [1, -12, 0.5], available_from: {value}}}
timing: {{horizon: 2 min, install: 3, refill: 5}}
safety: {{separation: 1.0, epsilon: 0.05}}
"""


def test_default_and_units() -> None:
    m = load_mission_text(BASE.format(value='"1.5 min"'), "m.yaml")
    assert m.drone("d1").available_from == 0.0
    assert m.drone("d2").available_from == 90.0


@pytest.mark.parametrize("value", ["-1", "120", '"3 min"'])
def test_outside_the_horizon_is_mc208_at_the_value(value: str) -> None:
    with pytest.raises(MissionError) as exc:
        load_mission_text(BASE.format(value=value), "m.yaml")
    (d,) = exc.value.diagnostics
    assert d.code == "MC208"
    assert d.span is not None and d.span.line == 11
    assert d.span.column == BASE.splitlines()[10].index("{value}") + 1
    assert d.hint and "available_from" in d.hint
