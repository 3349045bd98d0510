"""`drone_delay`: at t a drone is held up by a delay; its plan from t on is that much late
(rounded up to the period), and the sorties that would then land after the horizon are
reassigned. Replanned by `missionc.replan.handlers.drone_delay`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Literal

from missionc.ir.events.fields import FieldReader, FieldWriter
from missionc.ir.span import NO_SPAN, Span


@dataclass(frozen=True, slots=True)
class DroneDelay:
    name: str
    time: float
    drone: str
    delay: float
    """s, not negative."""
    span: Span = NO_SPAN
    kind: Literal["drone_delay"] = field(default="drone_delay", init=False, repr=False)

    SYNTAX: ClassVar[tuple[str, ...]] = ("drone_delay <drone> <time> <delay>",)

    @classmethod
    def read(cls, name: str, f: FieldReader, span: Span = NO_SPAN) -> DroneDelay:
        return cls(name, f.instant("time"), f.ref("drone"), f.duration("delay"), span)

    def write(self, out: FieldWriter) -> None:
        out.ref("drone", self.drone)
        out.instant("time", self.time)
        out.duration("delay", self.delay)
