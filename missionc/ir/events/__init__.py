"""Event IR: what can happen during a mission, one frozen dataclass per kind (a tagged
union: the class is the tag, its `kind` field the tag's name in files).

Each kind is one module here: the dataclass, its command-line forms (`SYNTAX`), and one
parser and one serialiser (`read` from a `FieldReader`, `write` to a `FieldWriter`) that
every surface uses: the mission file (`missionc.check`), the command line (`text`), the JSON
record of replan.json and the manifest (`record`). What an event does to a built plan is its
handler's (`missionc.replan.handlers`). A new kind is a module here, its import and its
member of the `Event` union (`KINDS` follows the union), a handler, its entries in
`schemas/mission.schema.json` and `schemas/manifest.schema.json` and its page
`missionc/explain/events/<kind>.md`.
"""

from __future__ import annotations

import dataclasses
from importlib import resources
from typing import TypeAlias, get_args

from missionc.ir.events.drone_delay import DroneDelay
from missionc.ir.events.drone_failure import DroneFailure, FailureMode
from missionc.ir.events.fields import FieldReader, FieldWriter, Pool
from missionc.ir.events.install_failure import InstallFailure
from missionc.ir.events.station_closed import StationClosed

Event: TypeAlias = DroneFailure | InstallFailure | StationClosed | DroneDelay

KINDS: tuple[type[Event], ...] = get_args(Event)
"""Every kind, in the order of the union, which is the order the command line tries their
forms."""


def kind_name(cls: type[Event]) -> str:
    """The name of a kind in files (`drone_failure`): its `kind` field's value."""
    tag = next(f for f in dataclasses.fields(cls) if f.name == "kind")
    assert isinstance(tag.default, str)
    return tag.default


BY_NAME: dict[str, type[Event]] = {kind_name(k): k for k in KINDS}
"""Each kind by its name in files."""


class _Names:
    """A FieldWriter that keeps the names an event writes, with what they name."""

    def __init__(self) -> None:
        self.names: list[tuple[Pool, str]] = []

    def ref(self, pool: Pool, name: str, key: str | None = None) -> None:
        self.names.append((pool, name))

    def instant(self, key: str, t: float | None) -> None:
        pass

    def duration(self, key: str, seconds: float) -> None:
        pass

    def choice(self, key: str, value: object, default: object) -> None:
        pass


def _names(event: Event) -> list[tuple[Pool, str]]:
    out = _Names()
    event.write(out)
    return out.names


def subject(event: Event) -> str:
    """What the event is about: the first drone, target or station it names ("" if none)."""
    return next((name for _, name in _names(event)), "")


def names(event: Event, pool: Pool) -> tuple[str, ...]:
    """The drones (or targets, or stations) the event names."""
    return tuple(name for p, name in _names(event) if p == pool)


def explain_page(kind: str) -> str | None:
    """The page of an event kind (`missionc explain drone_failure`), or None."""
    page = resources.files("missionc").joinpath("explain", "events", f"{kind}.md")
    return page.read_text(encoding="utf-8") if kind in BY_NAME and page.is_file() else None


__all__ = [
    "BY_NAME",
    "KINDS",
    "DroneDelay",
    "DroneFailure",
    "Event",
    "FailureMode",
    "FieldReader",
    "FieldWriter",
    "InstallFailure",
    "Pool",
    "StationClosed",
    "explain_page",
    "kind_name",
    "names",
    "subject",
]
