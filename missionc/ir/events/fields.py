"""The fields of one event, as every surface reads and writes them.

An event kind reads itself from a `FieldReader` and writes itself to a `FieldWriter`, so each
kind has one parser and one serialiser. Each surface implements the two with its own checks
and diagnostics: the mission file (`missionc.check`: MC102, MC201, MC208), the command line
(`missionc.ir.events.text`: MC603, MC604; the writer gives the event's file name) and the
JSON record of replan.json and the manifest (`missionc.ir.events.record`).

Keys are the mission file's (`drone`, `time`, `delay`, `mode`); a surface may spell them its
own way (the JSON record writes times and durations as `time_s`, `delay_s`).
"""

from __future__ import annotations

import enum
from typing import Literal, Protocol, TypeVar

Pool = Literal["drone", "target", "station"]
"""What a name refers to: a drone, a target or a station of the mission."""

C = TypeVar("C", bound=enum.Enum)


class FieldReader(Protocol):
    """The fields of one event as a surface holds them. A field the surface finds at fault is
    reported there and read as a placeholder (an empty name, 0 s), so that every fault is
    reported at once; the surface then refuses the event."""

    def ref(self, pool: Pool, key: str | None = None) -> str:
        """The name of a drone, target or station of the mission (field `key`, default the
        pool's name)."""
        ...

    def instant(self, key: str) -> float:
        """A time (s) on the mission clock."""
        ...

    def optional_instant(self, key: str) -> float | None:
        """A time (s) on the mission clock, or None when the field is not given."""
        ...

    def duration(self, key: str) -> float:
        """A length of time (s, not negative)."""
        ...

    def choice(self, key: str, default: C) -> C:
        """One value of the enum of `default`; `default` when the field is not given."""
        ...


class FieldWriter(Protocol):
    """Where an event writes its fields, in the order they name it (subject, time, the
    rest)."""

    def ref(self, pool: Pool, name: str, key: str | None = None) -> None: ...

    def instant(self, key: str, t: float | None) -> None: ...

    def duration(self, key: str, seconds: float) -> None: ...

    def choice(self, key: str, value: enum.Enum, default: enum.Enum) -> None: ...
