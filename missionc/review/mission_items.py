"""The items of a `QGC WPL 110` mission file, compared item by item within tolerances.

Input: the bytes of two `.waypoints` files and the tolerances. Output: the items that
changed, side by side (the old row and the new row, as the files write them), aligned on
their commands so that an inserted item shows as added rather than shifting every row.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass

EARTH_RADIUS = 6_378_137.0
"""WGS84 equatorial radius (m): converts a latitude/longitude difference into metres."""


@dataclass(frozen=True, slots=True)
class WplItem:
    """One row: sequence number, frame, command, four parameters, lat, lon, alt, the text."""

    seq: int
    frame: int
    command: int
    params: tuple[float, float, float, float]
    lat: float
    lon: float
    alt: float
    text: str

    @property
    def label(self) -> str:
        """The row as a person reads it: command name, parameters, coordinates."""
        from missionc.emit.items import Cmd  # (the emit package is heavy to import)

        try:
            name = Cmd(self.command).name
        except ValueError:
            name = f"MAV_CMD {self.command}"
        params = " ".join(f"{p:g}" for p in self.params)
        where = f" @ {self.lat:.7f} {self.lon:.7f} {self.alt:.3f} m" if self.lat or self.lon else ""
        return f"{name} [{params}]{where}"


@dataclass(frozen=True, slots=True)
class ItemChange:
    """An item that changed (both sides), was added (`old` None) or removed (`new` None)."""

    old_seq: int | None
    new_seq: int | None
    old: str | None
    new: str | None


def parse_wpl(data: bytes) -> tuple[WplItem, ...]:
    """The rows of a `QGC WPL 110` file (the header line skipped)."""
    rows = []
    for line in data.decode("utf-8").splitlines()[1:]:
        f = line.split("\t")
        if len(f) < 12:
            continue
        rows.append(
            WplItem(
                seq=int(f[0]),
                frame=int(f[2]),
                command=int(f[3]),
                params=(float(f[4]), float(f[5]), float(f[6]), float(f[7])),
                lat=float(f[8]),
                lon=float(f[9]),
                alt=float(f[10]),
                text=line,
            )
        )
    return tuple(rows)


def distance_m(a: WplItem, b: WplItem) -> float:
    """The distance between the coordinates of two items (m), altitude included."""
    lat = math.radians((a.lat + b.lat) / 2)
    north = math.radians(b.lat - a.lat) * EARTH_RADIUS
    east = math.radians(b.lon - a.lon) * EARTH_RADIUS * math.cos(lat)
    return math.sqrt(north**2 + east**2 + (b.alt - a.alt) ** 2)


def same_item(a: WplItem, b: WplItem, position: float, time: float) -> bool:
    """Equal within tolerances: coordinates within `position` metres, parameters (seconds,
    metres per second) within `time`."""
    return (
        a.frame == b.frame
        and a.command == b.command
        and all(abs(x - y) <= time for x, y in zip(a.params, b.params, strict=True))
        and distance_m(a, b) <= position
    )


def item_changes(old: bytes, new: bytes, position: float, time: float) -> tuple[ItemChange, ...]:
    """The items of two mission files that differ beyond the tolerances."""
    a, b = parse_wpl(old), parse_wpl(new)
    matcher = difflib.SequenceMatcher(
        a=[i.command for i in a], b=[i.command for i in b], autojunk=False
    )
    out: list[ItemChange] = []
    for op, i1, i2, j1, j2 in matcher.get_opcodes():
        pairs = list(zip(range(i1, i2), range(j1, j2), strict=False))
        for i, j in pairs:
            if op != "equal" or not same_item(a[i], b[j], position, time):
                out.append(ItemChange(a[i].seq, b[j].seq, a[i].label, b[j].label))
        out.extend(ItemChange(a[i].seq, None, a[i].label, None) for i in range(i1 + len(pairs), i2))
        out.extend(ItemChange(None, b[j].seq, None, b[j].label) for j in range(j1 + len(pairs), j2))
    return tuple(out)
