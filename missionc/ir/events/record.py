"""An event as a JSON record (the `event` of replan.json and of a replanned build's
manifest), and reading it back.

The record has the layout `schemas/manifest.schema.json` gives every kind: `name`, `kind`,
then the kind's fields under their mission-file keys, times and durations in seconds under
`<key>_s`. The fields of the first four kinds (`drone`, `target`, `station`, `delay_s`,
`mode`) are always present, null (or 0, or the default mode) when the kind has none, so that
every record reads the same way; a time not given (an install failure noticed at the end of
its hold) is written -1. `event_from_record(event_record(e)) == e` but for the span.
"""

from __future__ import annotations

import enum
import math
from typing import Any

from missionc.ir.events import BY_NAME, Event, Pool, kind_name
from missionc.ir.events.fields import C

UNSET_TIME = -1.0
"""`time_s` of a time not given."""

PADDING: dict[str, Any] = {
    "drone": None,
    "target": None,
    "station": None,
    "delay_s": 0.0,
    "mode": "land_at_station",
}
"""The fields every record carries, as a kind without them writes them."""


class MalformedRecord(ValueError):
    """A record that is not an event; its message says what is wrong with it."""


class _Writer:
    def __init__(self) -> None:
        self.data: dict[str, Any] = {}

    def ref(self, pool: Pool, name: str, key: str | None = None) -> None:
        self.data[key or pool] = name

    def instant(self, key: str, t: float | None) -> None:
        self.data[f"{key}_s"] = UNSET_TIME if t is None else t

    def duration(self, key: str, seconds: float) -> None:
        self.data[f"{key}_s"] = seconds

    def choice(self, key: str, value: enum.Enum, default: enum.Enum) -> None:
        self.data[key] = value.value


def event_record(e: Event) -> dict[str, Any]:
    """The JSON record of `e` (see the module docstring)."""
    out = _Writer()
    e.write(out)
    return {"name": e.name, "kind": kind_name(type(e)), **PADDING, **out.data}


class _Reader:
    """The FieldReader of a JSON record: strict types, MalformedRecord at the first fault."""

    def __init__(self, data: dict[str, Any]) -> None:
        self.data = data

    def _get(self, key: str) -> Any:
        if key not in self.data:
            raise MalformedRecord(f"no {key}")
        return self.data[key]

    def ref(self, pool: Pool, key: str | None = None) -> str:
        value = self._get(key or pool)
        if not isinstance(value, str):
            raise MalformedRecord(f"a {key or pool} that is not a name")
        return value

    def _number(self, key: str) -> float:
        value = self._get(key)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise MalformedRecord(f"a {key} that is not a number")
        if not math.isfinite(value):
            raise MalformedRecord(f"a {key} that is not finite")
        return float(value)

    def instant(self, key: str) -> float:
        return self._number(f"{key}_s")

    def optional_instant(self, key: str) -> float | None:
        t = self._number(f"{key}_s")
        return None if t < 0 else t

    def duration(self, key: str) -> float:
        seconds = self._number(f"{key}_s")
        if seconds < 0:
            raise MalformedRecord(f"a negative {key}_s")
        return seconds

    def choice(self, key: str, default: C) -> C:
        value = self.data.get(key, default.value)
        for option in type(default):
            if option.value == value:
                return option
        raise MalformedRecord(f"unknown {key} `{value}`")


def event_from_record(data: object) -> Event:
    """The event of a record written by `event_record`, without its span. Raises
    MalformedRecord saying what is wrong when `data` is not one."""
    if not isinstance(data, dict):
        raise MalformedRecord("not a JSON object")
    name, kind = data.get("name"), data.get("kind")
    if not isinstance(name, str):
        raise MalformedRecord("no name" if name is None else "a name that is not a string")
    if not isinstance(kind, str) or kind not in BY_NAME:
        raise MalformedRecord("no kind" if kind is None else f"unknown kind `{kind}`")
    return BY_NAME[kind].read(name, _Reader(data))
