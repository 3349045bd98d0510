"""A generated power-line mission: towers, one or two shield wires, stations, drones.

Input: a `LineScenario` (spans, diverter spacing, drones, capacity, stations, seed, and the
shape of the line). Output: a `GeneratedMission`, the mission file's text (checked by the
loader, so it is valid) and its figures. The same scenario always gives the same text.

The line starts at the origin heading `heading` degrees (east = 0, counter-clockwise); each
tower after the second turns it by up to ±`bend` degrees (0: straight). Span lengths vary by
up to ±`length_jitter` of `span_length`; tower heights stay within ±`height_jitter` metres
of `tower_height`, each at most `MAX_SLOPE` of its span above or below the last; the wires
sag by `SAG` of the mean span length. Diverters follow the powerline rules of the mission
file (`spacing`, `keep_clear`, one hold box 1.5 m above the wire). `stations` refilling
stations stand evenly along the line, `station_offset` metres to its side, alternately left
and right; the drones are spread over them in turn, their pads 6 m apart. The horizon,
unless given, is 1.5 times an estimate of the makespan (`makespan_estimate`), rounded up to
whole minutes.
"""

from __future__ import annotations

import dataclasses
import math
import random
from dataclasses import dataclass

from missionc.check.mission_file import load_mission_text
from missionc.check.powerline import DEFAULT_CONDUCTORS, LineSpec, targets_per_span

PAD_SPACING = 6.0
"""Metres between the pads of drones sharing a station (more than the separation)."""
MAX_SLOPE = 0.03
"""Largest rise of the wire between two towers, per metre of span."""
SAG = 0.01
"""Sag of a wire at mid-span, per metre of the mean span length."""


@dataclass(frozen=True, slots=True)
class LineScenario:
    spans: int
    drones: int
    capacity: int = 5
    stations: int = 0
    """0: one station per 2.5 spans (at least one)."""
    spacing: float = 10.0
    seed: int = 0
    span_length: float = 300.0
    length_jitter: float = 0.05
    tower_height: float = 40.0
    height_jitter: float = 5.0
    bend: float = 5.0
    heading: float = 0.0
    wires: int = 1
    station_offset: float = 40.0
    max_speed: float = 4.0
    max_climb: float = 2.0
    horizon_min: int | None = None
    assign_time_limit: float = 300.0
    name: str | None = None

    def __post_init__(self) -> None:
        if self.spans < 1 or self.drones < 1 or self.capacity < 1 or self.stations < 0:
            raise ValueError("spans, drones and capacity must be at least 1, stations at least 0")
        if self.spacing <= 0 or self.span_length <= 0 or self.tower_height <= 5:
            raise ValueError("spacing and span length must be positive, towers above 5 m")
        if self.wires not in (1, 2):
            raise ValueError("a line has one or two shield wires")
        if not 0 <= self.bend < 60:
            raise ValueError("the bend per tower must be in [0, 60) degrees")


@dataclass(frozen=True, slots=True)
class GeneratedMission:
    name: str
    text: str
    targets: int
    length: float
    horizon_min: int


@dataclass(frozen=True, slots=True)
class _Line:
    towers: tuple[tuple[float, float, float], ...]
    """(east, north, height) of each tower."""
    directions: tuple[tuple[float, float], ...]
    """Unit direction of each span."""


def _fmt(x: float) -> str:
    text = f"{x:.2f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def _line(sc: LineScenario, rng: random.Random) -> _Line:
    angle = math.radians(sc.heading)
    lo, hi = sc.tower_height - sc.height_jitter, sc.tower_height + sc.height_jitter
    towers = [(0.0, 0.0, round(sc.tower_height + rng.uniform(-1, 1) * sc.height_jitter, 1))]
    dirs = []
    for k in range(sc.spans):
        if k > 0:
            angle += math.radians(rng.uniform(-sc.bend, sc.bend))
        length = sc.span_length * (1.0 + rng.uniform(-1, 1) * sc.length_jitter)
        x, y, h = towers[-1]
        u = (math.cos(angle), math.sin(angle))
        step = MAX_SLOPE * length * rng.uniform(-1, 1)
        height = round(min(hi, max(lo, h + step)), 1)
        towers.append((round(x + length * u[0], 1), round(y + length * u[1], 1), height))
        dirs.append(u)
    return _Line(tuple(towers), tuple(dirs))


def _span_vectors(line: _Line) -> list[tuple[float, float, float]]:
    """(dx, dy, length) of each span between the rounded tower positions."""
    out = []
    for a, b in zip(line.towers, line.towers[1:], strict=False):
        dx, dy = b[0] - a[0], b[1] - a[1]
        out.append((dx, dy, math.hypot(dx, dy)))
    return out


def _point_along(line: _Line, s: float) -> tuple[float, float, tuple[float, float]]:
    """(east, north, span direction) at distance s along the line."""
    for a, (dx, dy, length) in zip(line.towers, _span_vectors(line), strict=False):
        if s <= length:
            u = (dx / length, dy / length)
            return a[0] + s * u[0], a[1] + s * u[1], u
        s -= length
    last = line.towers[-1]
    dx, dy, length = _span_vectors(line)[-1]
    return last[0], last[1], (dx / length, dy / length)


def _station_count(sc: LineScenario) -> int:
    return sc.stations or max(1, round(sc.spans / 2.5))


def _stations(sc: LineScenario, line: _Line) -> list[tuple[str, float, float, float]]:
    """(name, east, north, half side) of each station, alternately left and right."""
    total = sum(v[2] for v in _span_vectors(line))
    n = _station_count(sc)
    per = [0] * n
    for k in range(sc.drones):
        per[k % n] += 1
    out = []
    for k in range(n):
        x, y, u = _point_along(line, total * (k + 0.5) / n)
        side = 1.0 if k % 2 == 0 else -1.0
        left = (-u[1], u[0])
        cx = x + side * sc.station_offset * left[0]
        cy = y + side * sc.station_offset * left[1]
        half = max(8.0, PAD_SPACING * per[k] / 2 + 2.0)
        out.append((f"rs{k + 1}", round(cx, 1), round(cy, 1), half))
    return out


def _targets(sc: LineScenario, line: _Line) -> int:
    keep = 10.0
    per_wire = sum(targets_per_span(v[2], 4.0, keep, sc.spacing)[1] for v in _span_vectors(line))
    return per_wire * sc.wires


def makespan_estimate(sc: LineScenario, line_length: float, targets: int) -> float:
    """Seconds the fleet needs, roughly: trips of `capacity` diverters, each flown from a
    station at the mean distance of a quarter station interval along the line."""
    n_st = _station_count(sc)
    reach = math.hypot(sc.station_offset, line_length / (4 * n_st))
    climb = 2 * (sc.tower_height + 2) / sc.max_climb
    trip = 2 * reach / sc.max_speed + climb + sc.capacity * (5 + sc.spacing / sc.max_speed) + 30
    trips = math.ceil(targets / sc.capacity)
    return math.ceil(trips / sc.drones) * trip


def _towers_yaml(line: _Line) -> list[str]:
    return [
        f"    - {{name: tw{k + 1:02d}, position: [{_fmt(x)}, {_fmt(y)}], height: {_fmt(h)}, "
        "footprint: [4, 4]}"
        for k, (x, y, h) in enumerate(line.towers)
    ]


def _drones_yaml(sc: LineScenario, stations: list[tuple[str, float, float, float]]) -> list[str]:
    out = []
    used = [0] * len(stations)
    counts = [0] * len(stations)
    for k in range(sc.drones):
        counts[k % len(stations)] += 1
    v, vz = _fmt(sc.max_speed), _fmt(sc.max_climb)
    for k in range(sc.drones):
        i = k % len(stations)
        name, cx, cy, _ = stations[i]
        px = cx + PAD_SPACING * (used[i] - (counts[i] - 1) / 2)
        used[i] += 1
        out.append(
            f"  - {{name: d{k + 1:02d}, start: {name}, capacity: {sc.capacity}, "
            f"max_velocity: [{v}, {v}, {vz}], max_acceleration: 2, "
            f"pad: [{_fmt(px)}, {_fmt(cy)}, 1]}}"
        )
    return out


def line_mission(sc: LineScenario) -> GeneratedMission:
    """The mission file of scenario `sc` (see the module docstring), checked by the loader."""
    rng = random.Random(f"missionc-line-{sc.seed}")
    line = _line(sc, rng)
    stations = _stations(sc, line)
    length = sum(v[2] for v in _span_vectors(line))
    targets = _targets(sc, line)
    horizon = sc.horizon_min or max(
        10, math.ceil(1.5 * makespan_estimate(sc, length, targets) / 60)
    )
    name = sc.name or f"line_{sc.spans}span_{sc.drones}d_s{sc.seed}"
    xs = [t[0] for t in line.towers] + [s[1] for s in stations]
    ys = [t[1] for t in line.towers] + [s[2] for s in stations]
    margin = max(s[3] for s in stations) + 20.0
    top = max(t[2] for t in line.towers) + 20.0
    sag = _fmt(max(0.2, SAG * sc.span_length))
    wires = (
        [f"    - {{name: sw, lateral: 0, height: 0, sag: {sag}}}"]
        if sc.wires == 1
        else [
            f"    - {{name: swl, lateral: 3, height: 0, sag: {sag}}}",
            f"    - {{name: swr, lateral: -3, height: 0, sag: {sag}}}",
        ]
    )
    station_lines = [
        f"  - {{name: {nm}, min: [{_fmt(cx - h)}, {_fmt(cy - h)}, 0], "
        f"max: [{_fmt(cx + h)}, {_fmt(cy + h)}, 2]}}"
        for nm, cx, cy, h in stations
    ]
    text = "\n".join(
        [
            f"# Generated by `missionc generate line` (seed {sc.seed}): {sc.spans} spans, "
            f"{length / 1000:.2f} km, {targets} diverters,",
            f"# {sc.drones} drones of capacity {sc.capacity}, {len(stations)} stations.",
            f"mission: {name}",
            "origin: {lat: 40.4168, lon: -3.7038, alt: 650.0}",
            f"workspace: {{min: [{_fmt(min(xs) - margin)}, {_fmt(min(ys) - margin)}, 0], "
            f"max: [{_fmt(max(xs) + margin)}, {_fmt(max(ys) + margin)}, {_fmt(top)}]}}",
            "",
            "powerline:",
            "  towers:",
            *_towers_yaml(line),
            "  wires:",
            *wires,
            *_conductors(line.towers),
            f"  spacing: {_fmt(sc.spacing)} m",
            "  keep_clear: 10 m",
            "  hold: {size: [1.0, 1.0, 0.8], above: 1.5}",
            "  clearance: 0.5",
            "",
            "stations:",
            *station_lines,
            "",
            "drones:",
            *_drones_yaml(sc, stations),
            "",
            f"timing: {{horizon: {horizon} min, install: 5 s, refill: 20 s, period: 1 s, "
            "sample: 0.05 s}",
            "safety: {separation: 5 m, epsilon: 0.1 m}",
            "objective: {kind: makespan, energy_weight: 0.01}",
            f"solver: {{assignment: {{time_limit: {_fmt(sc.assign_time_limit)} s, gap: 0.05}}}}",
            f"export: {{firmware: ardupilot, altitude_mode: relative, "
            f"cruise_speed: {_fmt(sc.max_speed)} m/s}}",
            "",
        ]
    )
    load_mission_text(text, f"<generated {name}>")
    return GeneratedMission(name, text, targets, length, horizon)


def _conductors(towers: tuple[tuple[float, float, float], ...]) -> list[str]:
    """No phase conductors (`conductors: []`, a line of shield wires only) when a tower is
    too short for the default ones to hang with their clearance above its base; nothing
    (the defaults apply) otherwise."""
    deepest = max(below for _, _, below in DEFAULT_CONDUCTORS)
    clearance = next(
        f.default for f in dataclasses.fields(LineSpec) if f.name == "conductor_clearance"
    )
    assert isinstance(clearance, float)
    if min(h for _, _, h in towers) > deepest + clearance + 1.0:
        return []
    return ["  conductors: []  # towers too short for the default phase conductors"]
