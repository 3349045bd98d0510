"""What an event kind does to a built plan: its handler.

`apply(mission, plan, trajectory, event, reserve_delay) -> Applied`: the event applied (what
each drone keeps, the targets left over, the drones that can take them; `reserve_delay` is
how long a drone waiting on the ground takes to launch). `merge(mission, applied, new, plan)
-> Plan`: the kept plans with the reassignment's new sorties (by default `replan.merge`).
`when(event, plan)`: when the event happens in `plan` (None when it cannot), to keep chained
events in time order. `missionc.replan.handlers` holds one handler per kind.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

from missionc.ir.events import Event
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied
from missionc.replan.merge import merge
from missionc.replan.reassign import Reassignment

E = TypeVar("E", bound=Event)


def at_its_time(event: Event, plan: Plan) -> float | None:
    """The time the event gives."""
    return event.time


@dataclass(frozen=True, slots=True)
class Handler(Generic[E]):
    """The handler of one event kind (see the module docstring)."""

    apply: Callable[[Mission, Plan, Trajectory, E, float], Applied]
    merge: Callable[[Mission, Applied, Reassignment, Plan], Plan] = merge
    when: Callable[[E, Plan], float | None] = at_its_time
