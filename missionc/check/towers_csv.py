"""A tower CSV (a GIS export of a line survey) → towers in WGS84, with line:col diagnostics.

Input: the bytes of the file `powerline.towers_csv` names and the path it is shown under.
Output: one `CsvTower` per data row, in file order (the order along the line), each value
with the span of its cell; or a `MissionError` (MC231 the file cannot be read as UTF-8 text,
MC232 a header that lacks a column or has one the reader does not know, MC233 a cell that is
not a value of its column or a tower name that is not printable text of at most 64
characters, MC202 a tower named twice, MC240 more towers than `limits.MAX_TOWERS`), every
diagnostic pointing INTO the CSV at the line and column of the cell.

The format: a header row, then one row per tower; columns (any order, names case-blind):
`name`, `lat` (or `latitude`), `lon` (or `lng`, `longitude`), `ground` (ground altitude above
mean sea level at the tower base, or `ground_alt`, `elevation`), `height` (tower height above
its base), and optionally `footprint_along`, `footprint_across`. Lengths may carry units
(`"131 ft"`) as in the mission file; latitudes and longitudes are decimal degrees. The
delimiter is the header's: a comma, a semicolon or a tab (with a semicolon or a tab, a
decimal comma is read as a point, as spreadsheets in many locales write it). A UTF-8
byte-order mark, blank lines and lines starting with `#` are skipped.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass

from missionc.diagnostics import Diagnostic, MissionError, did_you_mean
from missionc.ir.span import Span
from missionc.syntax import limits
from missionc.syntax.units import Dim, to_si

COLUMNS = {
    "name": ("name",),
    "lat": ("lat", "latitude"),
    "lon": ("lon", "lng", "longitude"),
    "ground": ("ground", "ground_alt", "elevation"),
    "height": ("height",),
    "footprint_along": ("footprint_along",),
    "footprint_across": ("footprint_across",),
}
"""Each column and the header names it may be given by."""
REQUIRED = ("name", "lat", "lon", "ground", "height")


@dataclass(frozen=True, slots=True)
class CsvTower:
    """One row: the tower's name, latitude and longitude (degrees), ground altitude and
    height (m), footprint (m, along and across the line; None when not given), the span of
    the row (its first cell) and of each value by column."""

    name: str
    lat: float
    lon: float
    ground: float
    height: float
    footprint: tuple[float, float] | None
    span: Span
    cells: dict[str, Span]


def _delimiter(header: str) -> str:
    for d in (";", "\t", ","):
        if d in header:
            return d
    return ","


def _cells(line: str, delimiter: str) -> list[tuple[str, int]]:
    """The cells of one line with the 1-based column each starts at (csv's quoting rules:
    the values are the csv module's, the columns are found by walking the raw text)."""
    values = next(csv.reader([line], delimiter=delimiter), [])
    out: list[tuple[str, int]] = []
    pos = 0
    for value in values:
        out.append((value, pos + 1))
        if pos < len(line) and line[pos] == '"':
            end = pos + 1
            while end < len(line):
                if line[end] == '"' and end + 1 < len(line) and line[end + 1] == '"':
                    end += 2
                elif line[end] == '"':
                    break
                else:
                    end += 1
            nxt = line.find(delimiter, end)
        else:
            nxt = line.find(delimiter, pos)
        pos = len(line) if nxt < 0 else nxt + 1
    return out


def _text(data: bytes, display: str) -> str:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise MissionError(
            [
                Diagnostic(
                    "MC231",
                    "the tower CSV is not valid UTF-8",
                    Span(display, line, col),
                    "export the CSV as UTF-8",
                )
            ]
        ) from None
    return text.removeprefix("\ufeff")


def _header(cells: list[tuple[str, int]], line: int, display: str) -> dict[str, int]:
    """Column name → cell index; MC232 for an unknown or repeated name, or a missing one."""
    by_alias = {alias: col for col, aliases in COLUMNS.items() for alias in aliases}
    index: dict[str, int] = {}
    diags: list[Diagnostic] = []
    for i, (raw, col) in enumerate(cells):
        name = raw.strip().lower()
        key = by_alias.get(name)
        if key is None or key in index:
            what = "repeats" if key else "is not a column of a tower CSV"
            diags.append(
                Diagnostic(
                    "MC232",
                    f"header `{raw.strip()}` {what}",
                    Span(display, line, col),
                    did_you_mean(name, list(by_alias))
                    or "columns: " + ", ".join(COLUMNS) + " (remove the others)",
                )
            )
            continue
        index[key] = i
    missing = [c for c in REQUIRED if c not in index]
    if missing and not diags:
        diags.append(
            Diagnostic(
                "MC232",
                "the tower CSV has no column " + ", ".join(f"`{c}`" for c in missing),
                Span(display, line, 1),
                "the header needs name, lat, lon, ground, height",
            )
        )
    if diags:
        raise MissionError(diags)
    return index


def _number(text: str, decimal_comma: bool) -> float:
    t = text.strip()
    if decimal_comma:
        t = t.replace(",", ".")
    return float(t)


def _value(key: str, text: str, decimal_comma: bool, span: Span, diags: list[Diagnostic]) -> float:
    """The value of one cell; an MC233 for a bad one (then 0.0)."""
    try:
        if key in ("lat", "lon"):
            v = _number(text, decimal_comma)
            limit = 90.0 if key == "lat" else 180.0
            if not math.isfinite(v) or abs(v) > limit:
                raise ValueError(f"outside [-{limit:g}, {limit:g}] degrees")
            return v
        t = text.strip().replace(",", ".") if decimal_comma else text.strip()
        v = to_si(float(t) if _is_plain(t) else t, Dim.LENGTH)
        if not math.isfinite(v):
            raise ValueError("not a finite length")
        return v
    except ValueError as exc:
        reason = str(exc) if "degrees" in str(exc) or "unit" in str(exc) else "not a number"
        diags.append(
            Diagnostic(
                "MC233",
                f"`{text.strip()}` is not a valid {key} ({reason})",
                span,
                "latitudes and longitudes are decimal degrees (WGS84); lengths are metres "
                'or carry a unit ("131 ft")',
            )
        )
        return 0.0


def _is_plain(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


def _row(
    cells: list[tuple[str, int]],
    index: dict[str, int],
    line: int,
    display: str,
    decimal_comma: bool,
    diags: list[Diagnostic],
) -> CsvTower | None:
    width = max(index.values()) + 1
    if len(cells) < width:
        col = (cells[-1][1] + len(cells[-1][0])) if cells else 1
        diags.append(
            Diagnostic(
                "MC233",
                f"the row has {len(cells)} cell(s), the header {width}",
                Span(display, line, max(col, 1)),
                "give every column of the header a value",
            )
        )
        return None
    spans = {key: Span(display, line, cells[i][1]) for key, i in index.items()}
    name = cells[index["name"]][0].strip()
    if not name:
        diags.append(Diagnostic("MC233", "a tower needs a name", spans["name"], "name every tower"))
    elif not _is_tower_name(name):
        diags.append(
            Diagnostic(
                "MC233",
                f"`{name[:80]!r}` is not a tower name",
                spans["name"],
                f"a tower name of the CSV is printable text of at most "
                f"{limits.MAX_NAME_LENGTH} characters, such as `T101` or `T 101`",
            )
        )
    before = len(diags)
    values = {
        key: _value(key, cells[i][0], decimal_comma, spans[key], diags)
        for key, i in index.items()
        if key != "name"
    }
    footprint = None
    if "footprint_along" in values or "footprint_across" in values:
        footprint = (values.get("footprint_along", 2.0), values.get("footprint_across", 2.0))
    if len(diags) > before or not _is_tower_name(name):
        return None
    return CsvTower(
        name,
        values["lat"],
        values["lon"],
        values["ground"],
        values["height"],
        footprint,
        Span(display, line, cells[0][1]),
        spans,
    )


def _is_tower_name(name: str) -> bool:
    """A name a GIS export gives a tower (`T 101`, `101`): printable, within the length of
    every name (it labels the map, the log and the diagnostics; it is never a file's or a
    solver's name)."""
    return 0 < len(name) <= limits.MAX_NAME_LENGTH and name.isprintable()


def read_towers_csv(data: bytes, display: str) -> tuple[CsvTower, ...]:
    """The towers of a tower CSV, in file order (see the module docstring); `display` is the
    path the diagnostics name. Raises `MissionError` (MC231–MC233, MC202)."""
    text = _text(data, display)
    lines = [
        (n, ln)
        for n, ln in enumerate(text.splitlines(), start=1)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        raise MissionError(
            [Diagnostic("MC232", "the tower CSV is empty", Span(display, 1, 1), "add a header")]
        )
    header_line, header = lines[0]
    delimiter = _delimiter(header)
    index = _header(_cells(header, delimiter), header_line, display)
    diags: list[Diagnostic] = []
    towers: list[CsvTower] = []
    seen: dict[str, Span] = {}
    for n, ln in lines[1 : limits.MAX_TOWERS + 1]:
        t = _row(_cells(ln, delimiter), index, n, display, delimiter != ",", diags)
        if t is None:
            continue
        if t.name in seen:
            diags.append(
                Diagnostic(
                    "MC202",
                    f"duplicate tower name `{t.name}`",
                    t.cells["name"],
                    f"`{t.name}` is already the tower of line {seen[t.name].line}",
                )
            )
            continue
        seen[t.name] = t.cells["name"]
        towers.append(t)
    if len(lines) - 1 > limits.MAX_TOWERS:
        diags.append(
            Diagnostic(
                "MC240",
                f"the tower CSV has {len(lines) - 1:,} towers, more than the "
                f"{limits.MAX_TOWERS:,} missionc builds",
                Span(display, lines[limits.MAX_TOWERS + 1][0], 1),
                "split the line into missions of their own (one per section of line)",
            )
        )
    if diags:
        raise MissionError(diags)
    return tuple(towers)
