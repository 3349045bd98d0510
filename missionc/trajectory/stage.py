"""The trajectory stage's entry: Plan IR → Trajectory IR in the mission's formulation.

Input: Mission IR, Plan IR and optional `TrajectorySettings`. Output: the Trajectory IR and
the log of the NLPs solved: the epigraph formulation (`coupling.optimise_epigraph`: drone by
drone, then coupled) or the paper's smooth one (`smooth_nlp.optimise_smooth`). Raises
MissionError (MC404) when no trajectory reaches ε. A `GroupRunner` runs the epigraph NLPs in
worker processes and through the build cache (`parallel.py`); the smooth formulation is one
NLP, solved here.
"""

from __future__ import annotations

from missionc.ir.mission import Formulation, Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.trajectory.parallel import GroupRunner
from missionc.trajectory.settings import StageLog, TrajectorySettings


def optimise_logged(
    mission: Mission,
    plan: Plan,
    settings: TrajectorySettings | None = None,
    runner: GroupRunner | None = None,
) -> tuple[Trajectory, StageLog]:
    """Plan IR → Trajectory IR (every drone, waypoints every T up to the horizon), with the
    log of the NLPs solved. Raises MissionError (MC404) when no trajectory reaches ε."""
    settings = settings or TrajectorySettings()
    if mission.solver.formulation is Formulation.SMOOTH:
        from missionc.trajectory.smooth_nlp import optimise_smooth

        return optimise_smooth(mission, plan, settings)
    from missionc.trajectory.coupling import optimise_epigraph

    return optimise_epigraph(mission, plan, settings, runner)


def optimise(
    mission: Mission,
    plan: Plan,
    settings: TrajectorySettings | None = None,
    runner: GroupRunner | None = None,
) -> Trajectory:
    """Plan IR → Trajectory IR. Raises MissionError (MC404) when optimisation fails."""
    return optimise_logged(mission, plan, settings, runner)[0]
