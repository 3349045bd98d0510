"""`drone_failure`: a drone stops working at t.

It keeps what it flew; in flight, it installs nothing more and lands at its sortie's end
station (`land_at_station`, the default) or straight down where it is (`land_here`, a
landing site the others keep clear of). Its remaining targets go to the other drones,
reserves included. Replanned by `missionc.replan.handlers.drone_failure`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import ClassVar, Literal

from missionc.ir.events.fields import FieldReader, FieldWriter
from missionc.ir.span import NO_SPAN, Span


class FailureMode(enum.Enum):
    LAND_HERE = "land_here"
    LAND_AT_STATION = "land_at_station"


@dataclass(frozen=True, slots=True)
class DroneFailure:
    name: str
    time: float
    drone: str
    mode: FailureMode = FailureMode.LAND_AT_STATION
    span: Span = NO_SPAN
    kind: Literal["drone_failure"] = field(default="drone_failure", init=False, repr=False)

    SYNTAX: ClassVar[tuple[str, ...]] = (
        "<drone> fails at <time> [<mode>]",
        "drone_failure <drone> <time> [<mode>]",
    )
    """Its command-line forms (`missionc.ir.events.text`)."""

    @classmethod
    def read(cls, name: str, f: FieldReader, span: Span = NO_SPAN) -> DroneFailure:
        mode = f.choice("mode", FailureMode.LAND_AT_STATION)
        return cls(name, f.instant("time"), f.ref("drone"), mode, span)

    def write(self, out: FieldWriter) -> None:
        out.ref("drone", self.drone)
        out.instant("time", self.time)
        out.choice("mode", self.mode, FailureMode.LAND_AT_STATION)
