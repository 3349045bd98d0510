"""`station_closed`: from t on, no take-off from, landing in or refill at the station.

A drone flying towards it installs what it carries and lands in the open station it reaches
first; drones on the ground there (a reserve included) stay there; every later sortie that
would use it is cancelled and its targets reassigned. Replanned by
`missionc.replan.handlers.station_closed`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Literal

from missionc.ir.events.fields import FieldReader, FieldWriter
from missionc.ir.span import NO_SPAN, Span


@dataclass(frozen=True, slots=True)
class StationClosed:
    name: str
    time: float
    station: str
    span: Span = NO_SPAN
    kind: Literal["station_closed"] = field(default="station_closed", init=False, repr=False)

    SYNTAX: ClassVar[tuple[str, ...]] = ("station_closed <station> <time>",)

    @classmethod
    def read(cls, name: str, f: FieldReader, span: Span = NO_SPAN) -> StationClosed:
        return cls(name, f.instant("time"), f.ref("station"), span)

    def write(self, out: FieldWriter) -> None:
        out.ref("station", self.station)
        out.instant("time", self.time)
