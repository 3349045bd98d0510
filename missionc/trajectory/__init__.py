"""Trajectory stage: Plan IR → CasADi NLP over quintic motion primitives → Trajectory IR.

`optimise(mission, plan, settings=None) -> Trajectory` (raises MissionError MC404);
`optimise_logged(...)` also returns the log of the NLPs solved; a `GroupRunner` runs the NLPs
in worker processes and through the build cache.
"""

from __future__ import annotations

from missionc.trajectory.parallel import GroupRunner
from missionc.trajectory.settings import StageLog, TrajectorySettings
from missionc.trajectory.stage import optimise, optimise_logged

__all__ = ["GroupRunner", "StageLog", "TrajectorySettings", "optimise", "optimise_logged"]
