"""Scenario generators: mission files for fleet sizing and benchmarks.

`line.line_mission(LineScenario(...)) -> GeneratedMission`: a power line of any number of
spans (straight or bending, tower heights varying), stations on both sides, a fleet; the
text of its mission file, checked by the loader before it is returned.
"""

from __future__ import annotations

from missionc.generate.line import GeneratedMission, LineScenario, line_mission

__all__ = ["GeneratedMission", "LineScenario", "line_mission"]
