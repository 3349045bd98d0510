"""Trajectory stage: Plan IR → CasADi NLP over quintic motion primitives → Trajectory IR.

`optimise(mission, plan, settings=None) -> Trajectory` (raises MissionError MC404);
`optimise_logged(...)` also returns the log of the NLPs solved.
"""

from __future__ import annotations

from missionc.trajectory.settings import StageLog, TrajectorySettings
from missionc.trajectory.stage import optimise, optimise_logged

__all__ = ["StageLog", "TrajectorySettings", "optimise", "optimise_logged"]
