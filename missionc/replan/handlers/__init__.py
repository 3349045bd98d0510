"""One handler per event kind (`missionc.replan.handler.Handler`): what the event does to a
built plan. `apply_event` applies any event with its kind's handler.

Input of `apply_event`: Mission, Plan, Trajectory (a verified build) and an Event. Output:
an `Applied` (see `missionc.replan.applied`): the mission as it is after the event, the
plan of every drone cut at the event, the targets to reassign and the candidate drones with
the time and station they are ready. Errors are each handler's (MC601, MC602, MC604).
"""

from __future__ import annotations

from typing import Any

from missionc.ir.events import DroneDelay, DroneFailure, Event, InstallFailure, StationClosed
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied
from missionc.replan.handler import Handler
from missionc.replan.handlers import drone_delay, drone_failure, install_failure, station_closed

HANDLERS: dict[type[Event], Handler[Any]] = {
    DroneFailure: drone_failure.HANDLER,
    InstallFailure: install_failure.HANDLER,
    StationClosed: station_closed.HANDLER,
    DroneDelay: drone_delay.HANDLER,
}


def handler_for(event: Event) -> Handler[Any]:
    """The handler of the event's kind."""
    return HANDLERS[type(event)]


def apply_event(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    event: Event,
    *,
    reserve_delay: float | None = None,
) -> Applied:
    """The event applied to the plan by its kind's handler. `reserve_delay` (s, default
    T_rs) is how long a drone waiting on the ground takes to launch after the event."""
    delay = mission.timing.t_refill if reserve_delay is None else reserve_delay
    return handler_for(event).apply(mission, plan, trajectory, event, delay)
