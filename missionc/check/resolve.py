"""Resolution and checking: schema-valid mission data → frozen Mission IR.

Input: data and SourceMap of a mission file that passed the schema. Output: a `Mission`, or a
`MissionError` with every MC2xx diagnostic found (unknown or duplicate names, empty boxes,
targets inside obstacles or outside the workspace, bad starts, impossible horizons...).
"""

from __future__ import annotations

import hashlib
import itertools
import math
import ntpath
import posixpath
from collections.abc import Callable
from typing import Any

import numpy as np

from missionc.check import buildable, geographic, powerline
from missionc.check.feasibility import feasibility
from missionc.check.inputs import Inputs
from missionc.check.overlaps import box_overlaps
from missionc.check.towers_csv import CsvTower, read_towers_csv
from missionc.diagnostics import DiagnosticSink, MissionError, did_you_mean
from missionc.ir.events import BY_NAME, Event, Pool
from missionc.ir.events.fields import C
from missionc.ir.formula import Formula
from missionc.ir.mission import (
    AltitudeMode,
    Box,
    Drone,
    DroneRole,
    Firmware,
    Formulation,
    Home,
    InputFile,
    Mission,
    Objective,
    ObjectiveKind,
    Obstacle,
    ObstacleKind,
    OrientedBox,
    Origin,
    Requirement,
    Safety,
    Smoothing,
    SolverOptions,
    Station,
    Target,
    Timing,
    Tower,
    Vec3,
)
from missionc.ir.mission import Export as ExportOptions
from missionc.ir.solid import solids_overlap
from missionc.ir.span import Span
from missionc.syntax import limits
from missionc.syntax.units import Dim, to_si
from missionc.syntax.yaml_source import Path, SourceMap
from missionc.vehicle.clock import divides, wall_start
from missionc.vehicle.legtime import axis_time

FormulaParser = Callable[[str, Callable[[int, int], Span], float], Formula]


class _Ctx:
    """The checking context: the source map, the sink, and the names declared so far."""

    def __init__(self, smap: SourceMap, sink: DiagnosticSink, inputs: Inputs | None = None) -> None:
        self.smap = smap
        self.sink = sink
        self.inputs = inputs
        """Reads the files the mission names (relative to the mission file); None: none."""
        self.names: dict[str, Span] = {}
        self.broken: set[str] = set()
        """Stations defined with errors: no follow-up diagnostics about them."""
        self.origin: Origin | None = None
        """The origin once known: metre fields holding its latitude and longitude are MC230."""

    def declare(self, name: str, path: Path) -> bool:
        """Declare a name once (MC202 for a second definition); False if it is a duplicate."""
        span = self.smap.span((*path, "name"))
        if name in self.names:
            self.sink.error(
                "MC202",
                f"duplicate name `{name}`",
                span,
                hint=f"`{name}` is already defined at line {self.names[name].line}",
            )
            return False
        self.names[name] = span
        return True

    def span(self, path: Path) -> Span:
        return self.smap.span(path)

    def q(self, value: Any, dim: Dim, path: Path, default: float | None = None) -> float:
        if value is None:
            if default is None:
                self.sink.error(
                    "MC102",
                    f"missing value at `{'.'.join(map(str, path))}`",
                    self.span(path),
                    hint="see schemas/mission.schema.json",
                )
                return 0.0
            return default
        try:
            si = to_si(value, dim)
        except ValueError as exc:
            self.sink.error(
                "MC103",
                str(exc),
                self.span(path),
                hint='plain numbers are SI; strings may carry a unit, e.g. "2 min"',
            )
            return default if default is not None else 0.0
        problem = limits.magnitude_problem(si, dim)
        if problem:
            self.sink.error("MC103", problem, self.span(path), hint="is a digit too many?")
            return default if default is not None else 0.0
        return si

    def vec(self, value: Any, dim: Dim, path: Path) -> Vec3:
        if not isinstance(value, list):
            v = self.q(value, dim, path)
            return (v, v, v)
        vals = [self.q(x, dim, (*path, i)) for i, x in enumerate(value)]
        return (vals[0], vals[1], vals[2])

    def box(self, d: dict[str, Any], path: Path, what: str) -> Box | None:
        if geographic.is_geographic(d):
            return geographic.station_box(self, d, path, self.origin) if self.origin else None
        if not all(k in d for k in ("min", "max")):
            missing = next(k for k in ("min", "max") if k not in d)
            self.sink.error(
                "MC102",
                f"missing field `{missing}` in {what}",
                self.span(path),
                "give `min` and `max` corners [east, north, up] in metres, or `lat`, `lon`, "
                "`ground` and `size`",
            )
            return None
        lo = self.vec(d["min"], Dim.LENGTH, (*path, "min"))
        hi = self.vec(d["max"], Dim.LENGTH, (*path, "max"))
        if geographic.degrees_in_metres(self, lo, self.origin, (*path, "min"), f"{what}: `min`"):
            return None
        bad = [ax for ax, a, b in zip("xyz", lo, hi, strict=True) if a > b]
        if bad:
            self.sink.error(
                "MC203",
                f"{what} has min > max on axis {', '.join(bad)}",
                self.span((*path, "max")),
                hint="swap the corners: `min` is the lower corner, `max` the upper",
            )
            return None
        return Box(lo, hi)


def resolve(
    data: dict[str, Any],
    smap: SourceMap,
    sha256: str,
    parse_formula: FormulaParser | None = None,
    check_formula: Callable[..., list[Any]] | None = None,
    *,
    inputs: Inputs | None = None,
) -> Mission:
    """Build the Mission IR from schema-valid data; raise MissionError with MC2xx findings.
    `inputs` reads the files the mission names (a tower CSV, paths relative to the mission
    file; MC231 when it cannot)."""
    sink = DiagnosticSink()
    c = _Ctx(smap, sink, inputs)
    csv_towers, read = _tower_csv(c, data.get("powerline"))
    first = geographic.first_tower(c, data.get("powerline"), csv_towers)
    origin = geographic.default_origin(c, data, first) or Origin(0.0, 0.0, 0.0)
    c.origin = origin if not sink.has_errors else None
    auto = "min" not in data["workspace"]
    ws = Box((-math.inf,) * 3, (math.inf,) * 3) if auto else _workspace_box(c, data)
    obstacles, stations, homes, targets = _regions(c, data, ws)
    declare = c.declare

    line = None
    if "powerline" in data:
        # an automatic workspace's floor is the lowest of the towers' bases and these boxes'
        boxes = [s.box for s in stations] + [h.box for h in homes]
        floors = [b.lo[2] for b in boxes] if auto else [ws.lo[2]]
        given = (len(targets), len(obstacles))
        line = _powerline(c, data["powerline"], declare, given, csv_towers, floors, auto)
        if line is not None:
            targets.extend(line.targets)
            obstacles.extend(line.obstacles)
    if auto:
        ws = geographic.auto_workspace(
            c,
            data["workspace"],
            [(t.base, t.footprint) for t in (line.powerline.towers if line else ())],
            [s.box for s in stations] + [h.box for h in homes],
        )

    timing = _timing(c, data["timing"])
    safety = _safety(c, data["safety"])
    drones = _drones(c, data["drones"], stations, homes, timing, safety)
    if not ("powerline" in data and line is None and sink.has_errors):  # why no target: said
        _check_targets(c, targets, obstacles, ws)

    mission_name = str(data["mission"])
    objective = _objective(c, data.get("objective") or {})
    smoothing_d = data.get("smoothing") or {}
    smoothing = Smoothing(
        float(smoothing_d.get("stl", 10.0)), float(smoothing_d.get("separation", 5.0))
    )
    solver = _solver(c, data.get("solver") or {})
    export = _export(c, data.get("export") or {})
    names = {
        "workspace",
        *(r.name for group in (stations, homes, targets, obstacles) for r in group),
    }
    formulas = (parse_formula, check_formula)
    requirements = _requirements(c, data.get("requirements") or [], drones, names, timing, formulas)

    events = _events(c, data.get("events") or [], declare, drones, targets, stations, timing)

    if not sink.has_errors:
        _check_horizon(c, drones, targets, stations, timing, mission_name)
    sink.check()
    mission = Mission(
        name=mission_name,
        source_file=smap.file,
        source_sha256=sha256,
        origin=origin,
        workspace=ws,
        obstacles=tuple(obstacles),
        stations=tuple(stations),
        homes=tuple(homes),
        targets=tuple(targets),
        drones=tuple(drones),
        timing=timing,
        safety=safety,
        objective=objective,
        smoothing=smoothing,
        solver=solver,
        requirements=tuple(requirements),
        events=events,
        export=export,
        powerline=line.powerline if line else None,
        description=str(data.get("description", "")),
        span=c.span(("mission",)),
        inputs=read,
    )
    sink.extend(feasibility(mission))
    sink.check()
    return mission


def _workspace_box(c: _Ctx, data: dict[str, Any]) -> Box:
    return c.box(data["workspace"], ("workspace",), "the workspace") or Box((0, 0, 0), (0, 0, 0))


def _tower_csv(
    c: _Ctx, d: dict[str, Any] | None
) -> tuple[tuple[CsvTower, ...], tuple[InputFile, ...]]:
    """The towers of `powerline.towers_csv` and the file read (MC231 when it cannot be, or
    is named by an absolute path; MC102 when `towers` is given too, or neither)."""
    if not d:
        return (), ()
    path: Path = ("powerline", "towers_csv")
    if "towers_csv" not in d:
        if "towers" not in d:
            c.sink.error(
                "MC102",
                "missing field `towers` in powerline",
                c.smap.span(("powerline",), key=True),
                "list the towers, or name a CSV of them with `towers_csv:`",
            )
        return (), ()
    if "towers" in d:
        c.sink.error(
            "MC102",
            "powerline has both `towers` and `towers_csv`",
            c.smap.span(path, key=True),
            "give the towers in the mission file or in the CSV, not both",
        )
        return (), ()
    ref = str(d["towers_csv"])
    raw = _read_named(c, ref, path, "the tower CSV")
    if raw is None:
        return (), ()
    try:
        towers = read_towers_csv(raw, c.inputs.where(ref) if c.inputs else ref)
    except MissionError as exc:
        c.sink.extend(exc.diagnostics)
        return (), ()
    return towers, (InputFile(posixpath.normpath(ref), hashlib.sha256(raw).hexdigest()),)


def _read_named(c: _Ctx, ref: str, path: Path, what: str) -> bytes | None:
    """The bytes of the file `ref` the mission names at `path` (relative to the mission
    file's folder), or None after MC231 (or the reader's MC107, MC606)."""
    why = None
    if c.inputs is None:
        why = "no file can be read here"
    elif posixpath.isabs(ref) or ntpath.isabs(ref) or "\\" in ref or "\x00" in ref:
        why = "it is not a relative path"
    if why is not None:
        c.sink.error(
            "MC231",
            f"cannot read {what} `{ref[:200]}`: {why}",
            c.span(path),
            "give its path relative to the mission file's folder, with `/` between folders "
            "(the build folder keeps a copy under source/)",
        )
        return None
    assert c.inputs is not None
    try:
        return c.inputs.read(ref, c.span(path), unreadable="MC231")
    except MissionError as exc:
        c.sink.extend(exc.diagnostics)
        return None


def _region_boxes(
    c: _Ctx, data: dict[str, Any], key: str, what: str, ws: Box, in_workspace: bool
) -> list[tuple[int, dict[str, Any], Box, Span]]:
    """(index, item, box, span) of the valid boxes of section `key`, each declared once;
    MC210 when one must lie in the workspace and does not."""
    out = []
    for i, d in enumerate(data.get(key) or []):
        p: Path = (key, i)
        b = c.box(d, p, f"{what} `{d['name']}`")
        if b is None and key == "stations":
            c.broken.add(d["name"])
        if c.declare(d["name"], p) and b:
            out.append((i, d, b, c.span(p)))
            if in_workspace and not b.inside(ws):
                c.sink.error(
                    "MC210",
                    f"{what} `{d['name']}` is not inside the workspace",
                    c.span(p),
                    hint=f"move the {what} or enlarge the workspace",
                )
    return out


def _regions(
    c: _Ctx, data: dict[str, Any], ws: Box
) -> tuple[list[Obstacle], list[Station], list[Home], list[Target]]:
    """The obstacles, stations, homes and targets the file lists (not the power line's)."""
    obstacles = [
        Obstacle(d["name"], b, ObstacleKind.BOX, span)
        for _, d, b, span in _region_boxes(c, data, "obstacles", "obstacle", ws, False)
    ]
    stations = [
        Station(d["name"], b, span)
        for _, d, b, span in _region_boxes(c, data, "stations", "station", ws, True)
    ]
    homes = [
        Home(d["name"], b, span)
        for _, d, b, span in _region_boxes(c, data, "homes", "home", ws, True)
    ]
    targets = [
        Target(
            d["name"],
            b,
            span,
            c.vec(d["wire_point"], Dim.LENGTH, ("targets", i, "wire_point"))
            if "wire_point" in d
            else None,
        )
        for i, d, b, span in _region_boxes(c, data, "targets", "target", ws, False)
    ]
    return obstacles, stations, homes, targets


def _safety(c: _Ctx, sf: dict[str, Any]) -> Safety:
    safety = Safety(
        c.q(sf["separation"], Dim.LENGTH, ("safety", "separation")),
        c.q(sf["epsilon"], Dim.LENGTH, ("safety", "epsilon")),
    )
    if safety.separation < 0 or safety.epsilon < 0:
        c.sink.error(
            "MC214",
            "separation and epsilon must not be negative",
            c.span(("safety",)),
            hint="distances are metres, 0 or more",
        )
    return safety


def _drones(
    c: _Ctx,
    items: list[dict[str, Any]],
    stations: list[Station],
    homes: list[Home],
    timing: Timing,
    safety: Safety,
) -> list[Drone]:
    """The drones, their pads apart (MC213) and at least one active (MC215)."""
    station_names = {s.name for s in stations}
    home_names = {h.name for h in homes} | station_names
    drones: list[Drone] = []
    for i, d in enumerate(items):
        p = ("drones", i)
        drone = _drone(c, d, p, stations, station_names, home_names, c.names, c.broken, timing)
        if c.declare(d["name"], p) and drone is not None:
            drones.append(drone)
    _check_pads(c, drones, safety)
    if drones and not any(d.role is DroneRole.ACTIVE for d in drones):
        c.sink.error(
            "MC215",
            "the mission has no active drone",
            c.smap.span(("drones",), key=True),
            hint="set `role: active` on at least one drone",
        )
    return drones


def _check_targets(c: _Ctx, targets: list[Target], obstacles: list[Obstacle], ws: Box) -> None:
    """At least one target (MC216), each in the workspace (MC205) and clear of the
    obstacles (MC204)."""
    if not targets:
        c.sink.error(
            "MC216",
            "the mission has no target",
            c.span(()),
            hint="add `targets:` or a `powerline:` section whose spans fit diverters",
        )
    hits = box_overlaps([t.box for t in targets], [ob.box for ob in obstacles])
    for t, candidates in zip(targets, hits, strict=True):
        if not t.box.inside(ws):
            c.sink.error(
                "MC205",
                f"target `{t.name}` is outside the workspace",
                t.span,
                hint="enlarge the workspace or move the target",
            )
        hit = _first_overlap(t, candidates, obstacles)
        if hit is not None:
            ob = obstacles[hit]
            c.sink.error(
                "MC204",
                f"target `{t.name}` overlaps obstacle `{ob.name}`",
                t.span,
                hint="move the target, or reduce the obstacle's clearance"
                if ob.kind is not ObstacleKind.BOX
                else "move the target or the obstacle",
            )


def _first_overlap(t: Target, candidates: list[int], obstacles: list[Obstacle]) -> int | None:
    """The first of the obstacles whose outlines `t`'s box meets (`candidates`, ascending)
    whose solid it meets too (the outline is the solid of an axis-aligned obstacle)."""
    hold = OrientedBox.axis_aligned(t.box.lo, t.box.hi)
    for i in candidates:
        ob = obstacles[i]
        if ob.shape is None or solids_overlap(hold, ob.solid):
            return i
    return None


def _requirements(
    c: _Ctx,
    items: list[dict[str, Any]],
    drones: list[Drone],
    region_names: set[str],
    timing: Timing,
    formulas: tuple[FormulaParser | None, Callable[..., list[Any]] | None],
) -> list[Requirement]:
    """The requirements whose formulas parse (and check) against the drones and the regions
    named, with the expression language's parser and checker `formulas`."""
    from missionc.syntax.yaml_source import locate_in_scalar

    parse_formula, check_formula = formulas
    out: list[Requirement] = []
    for i, d in enumerate(items):
        p = ("requirements", i)
        if not c.declare(d["name"], p):
            continue
        if parse_formula is None:
            continue
        text = str(d["formula"])
        try:
            f = parse_formula(text, locate_in_scalar(c.smap, (*p, "formula"), text), timing.horizon)
        except MissionError as exc:
            c.sink.extend(exc.diagnostics)
            continue
        if check_formula is not None:
            c.sink.extend(
                check_formula(f, [dr.name for dr in drones], region_names, timing.horizon)
            )
        out.append(Requirement(d["name"], text, f, c.span(p)))
    return out


def _tower(
    c: _Ctx, t: dict[str, Any], p: Path, declare: Callable[[str, Path], bool]
) -> Tower | None:
    """A tower of the mission file: by `position` (metres from the origin) or by `lat`,
    `lon` and `ground` (MC217 for a bad height or footprint, MC230 for degrees in metres)."""
    fp = t.get("footprint", [2.0, 2.0])
    foot = (
        c.q(fp[0], Dim.LENGTH, (*p, "footprint", 0)),
        c.q(fp[1], Dim.LENGTH, (*p, "footprint", 1)),
    )
    height = c.q(t["height"], Dim.LENGTH, (*p, "height"))
    if height <= 0 or min(foot) < 0:
        c.sink.error(
            "MC217",
            f"tower `{t['name']}` needs a positive height and footprint",
            c.span(p),
            hint="heights and footprints are metres, greater than 0",
        )
        return None
    if geographic.is_geographic(t):
        base = geographic.tower_base(c, t, p, c.origin) if c.origin else None
    elif "position" not in t:
        c.sink.error(
            "MC102",
            f"missing field `position` in tower `{t['name']}`",
            c.span(p),
            "give `position: [east, north]` in metres, or `lat`, `lon` and `ground`",
        )
        base = None
    else:
        pos = [c.q(v, Dim.LENGTH, (*p, "position", k)) for k, v in enumerate(t["position"])]
        what = f"the position of tower `{t['name']}`"
        if geographic.degrees_in_metres(c, pos, c.origin, (*p, "position"), what):
            return None
        base = (pos[0], pos[1], pos[2] if len(pos) == 3 else 0.0)
    if base is None or not declare(t["name"], p):
        return None
    return Tower(t["name"], base, height, foot, c.span(p))


def _csv_tower(c: _Ctx, t: CsvTower, declare: Callable[[str, Path], bool]) -> Tower | None:
    """A tower of the tower CSV (MC217 for a bad height or footprint; names share the
    mission's namespace, MC202 pointing into the CSV)."""
    foot = t.footprint or (2.0, 2.0)
    if t.height <= 0 or min(foot) < 0:
        c.sink.error(
            "MC217",
            f"tower `{t.name}` needs a positive height and footprint",
            t.cells["height"],
            hint="heights and footprints are metres, greater than 0",
        )
        return None
    base = geographic.csv_tower_base(c, t, c.origin) if c.origin else None
    if base is None:
        return None
    if t.name in c.names:
        c.sink.error(
            "MC202",
            f"duplicate name `{t.name}`",
            t.cells["name"],
            hint=f"`{t.name}` is already defined at line {c.names[t.name].line}",
        )
        return None
    c.names[t.name] = t.cells["name"]
    return Tower(t.name, base, t.height, foot, t.span)


def _towers(
    c: _Ctx,
    d: dict[str, Any],
    declare: Callable[[str, Path], bool],
    csv_towers: tuple[CsvTower, ...],
) -> list[Tower] | None:
    """The power line's towers, from the mission file or its tower CSV (MC217 for a bad
    one); None when two consecutive towers stand at the same place, or the positions are
    pasted degrees (MC230)."""
    base: Path = ("powerline",)
    if csv_towers:
        found = [_csv_tower(c, t, declare) for t in csv_towers]
    else:
        found = [
            _tower(c, t, (*base, "towers", i), declare) for i, t in enumerate(d.get("towers") or [])
        ]
    if any(x.code == "MC230" for x in c.sink.items):
        return None
    towers = [t for t in found if t is not None]
    for a, b in itertools.pairwise(towers):
        if math.hypot(b.base[0] - a.base[0], b.base[1] - a.base[1]) < 1e-6:
            c.sink.error(
                "MC217",
                f"towers `{a.name}` and `{b.name}` stand at the same place",
                b.span,
                hint="consecutive towers must be apart",
            )
            return None
    return towers


def _wires(c: _Ctx, d: dict[str, Any]) -> tuple[list[powerline.WireSpec], ...]:
    """The power line's shield wires and phase conductors (the default circuit when the
    section has no `conductors`, with the shield wires' largest sag), each named once."""
    base: Path = ("powerline",)
    wires: list[powerline.WireSpec] = []
    conductors: list[powerline.WireSpec] = []
    names: set[str] = set()
    for key in ("wires", "conductors"):
        phase = key == "conductors"
        for i, w in enumerate(d.get(key, [])):
            p: Path = (*base, key, i)
            if w["name"] in names:
                c.sink.error(
                    "MC202",
                    f"duplicate wire name `{w['name']}`",
                    c.span((*p, "name")),
                    hint="give each shield wire and conductor its own name",
                )
                continue
            names.add(w["name"])
            shield_sag = max((x.sag for x in wires), default=0.0) if phase else 0.0
            sag = c.q(w.get("sag"), Dim.LENGTH, (*p, "sag"), shield_sag)
            height = (
                -c.q(w["below"], Dim.LENGTH, (*p, "below"))
                if phase
                else c.q(w.get("height", 0), Dim.LENGTH, (*p, "height"))
            )
            lateral = c.q(w.get("lateral", 0), Dim.LENGTH, (*p, "lateral"))
            spec = powerline.WireSpec(w["name"], lateral, height, sag, c.span(p), phase)
            (conductors if phase else wires).append(spec)
    if "conductors" not in d:
        sag = max((x.sag for x in wires), default=0.0)
        span = c.smap.span(base, key=True)
        conductors = [
            powerline.WireSpec(name, lateral, -below, sag, span, True)
            for name, lateral, below in powerline.DEFAULT_CONDUCTORS
            if name not in names
        ]
    return wires, conductors


def _conductors_above_ground(c: _Ctx, spec: powerline.LineSpec) -> bool:
    """MC217 when a conductor would attach at or below a tower's base."""
    for t in spec.towers:
        for w in spec.conductors:
            if t.height + w.height <= 0:
                c.sink.error(
                    "MC217",
                    f"conductor `{w.name}` hangs {-w.height:g} m below the top of tower "
                    f"`{t.name}`, which is {t.height:g} m high",
                    t.span,
                    hint="list the tower's conductors in `powerline.conductors` "
                    "(`conductors: []` for none)",
                )
                return False
    return True


def _powerline(
    c: _Ctx,
    d: dict[str, Any],
    declare: Callable[[str, Path], bool],
    given: tuple[int, int],
    csv_towers: tuple[CsvTower, ...],
    floors: list[float],
    floor_at_towers: bool,
) -> powerline.GeneratedLine | None:
    """The targets and obstacles of a `powerline` section (MC217, MC218; MC217 and MC240
    from `buildable.line_problems` before anything is generated, with the `given` numbers
    of targets and obstacles the file lists), or None. The workspace's floor is the lowest
    of `floors`, and of the towers' bases when `floor_at_towers` (an automatic workspace):
    ground obstacles stand only above it."""
    base: Path = ("powerline",)
    towers = _towers(c, d, declare, csv_towers)
    if towers is None:
        return None
    wires, conductors = _wires(c, d)
    spacing = c.q(d["spacing"], Dim.LENGTH, (*base, "spacing"))
    keep = c.q(d["keep_clear"], Dim.LENGTH, (*base, "keep_clear"))
    hold = d["hold"]
    size = c.vec(hold["size"], Dim.LENGTH, (*base, "hold", "size"))
    if spacing <= 0:
        c.sink.error(
            "MC217",
            "diverter spacing must be positive",
            c.span((*base, "spacing")),
            hint="10 m is usual on shield wires",
        )
        return None
    if min(size) <= 0:
        c.sink.error(
            "MC217",
            "the hold box needs a positive size",
            c.span((*base, "hold", "size")),
            hint="e.g. `size: [1, 1, 0.8]`",
        )
        return None
    spec = powerline.LineSpec(
        tuple(towers),
        tuple(wires),
        spacing,
        keep,
        size,
        c.q(hold["above"], Dim.LENGTH, (*base, "hold", "above")),
        c.q(hold.get("lateral", 0), Dim.LENGTH, (*base, "hold", "lateral")),
        c.q(d.get("clearance", 0.5), Dim.LENGTH, (*base, "clearance")),
        c.q(d["wire_piece"], Dim.LENGTH, (*base, "wire_piece")) if "wire_piece" in d else None,
        tuple(conductors),
        c.q(d.get("conductor_clearance"), Dim.LENGTH, (*base, "conductor_clearance"), 4.6),
        c.q(d.get("insulator"), Dim.LENGTH, (*base, "insulator"), 1.5),
        min(floors + [t.base[2] for t in towers] if floor_at_towers else floors, default=0.0),
    )
    for diag in buildable.line_problems(spec, c.smap, given):
        c.sink.items.append(diag)
    if c.sink.has_errors or len(towers) < 2:
        return None
    if not _conductors_above_ground(c, spec):
        return None
    line = powerline.generate(spec)
    for sg in line.spans:
        if sg.n_targets == 0:
            a, b = towers[sg.a], towers[sg.b]
            c.sink.warning(
                "MC218",
                f"span {a.name}–{b.name} ({sg.length:.1f} m) is too short "
                "for any diverter after the keep-clear distance",
                b.span,
                hint="reduce `keep_clear` or check the tower positions",
            )
    for t in line.targets:
        declare(t.name, (*base,))
    return line


def _timing(c: _Ctx, d: dict[str, Any]) -> Timing:
    p: Path = ("timing",)
    horizon = c.q(d["horizon"], Dim.TIME, (*p, "horizon"))
    t_ins = c.q(d["install"], Dim.TIME, (*p, "install"))
    t_rs = c.q(d["refill"], Dim.TIME, (*p, "refill"))
    period = c.q(d.get("period"), Dim.TIME, (*p, "period"), 1.0)
    sample = c.q(d.get("sample"), Dim.TIME, (*p, "sample"), 0.05)
    ok = True
    shortest = {"horizon": 0.0, "period": limits.MIN_PERIOD, "sample": limits.MIN_SAMPLE}
    for name, v in (("horizon", horizon), ("period", period), ("sample", sample)):
        if v <= 0 or v < shortest[name]:
            c.sink.error(
                "MC214",
                f"`timing.{name}` must be positive"
                + (f" and at least {shortest[name]:g} s" if shortest[name] else ""),
                c.span((*p, name)),
                hint="durations are seconds, greater than 0",
            )
            ok = False
    for name, v in (("install", t_ins), ("refill", t_rs)):
        if v < 0:
            c.sink.error(
                "MC214",
                f"`timing.{name}` must not be negative",
                c.span((*p, name)),
                hint="dwell times are seconds, 0 or more",
            )
            ok = False
    if not ok:
        return Timing(1.0, 0.0, 0.0)
    if not divides(sample, period):
        c.sink.error(
            "MC214",
            f"the sample period {sample:g} s does not divide the motion period {period:g} s",
            c.span((*p, "sample")),
            hint="pick a sample period such as period/20",
        )
    elif sample > period:
        c.sink.error(
            "MC214",
            "the sample period is longer than the motion period",
            c.span((*p, "sample")),
            hint="pick a sample period such as period/20",
        )
    if horizon / period > 200_000:
        c.sink.error(
            "MC214",
            "the horizon has more than 200000 motion periods",
            c.span((*p, "horizon")),
            hint="raise `timing.period`",
        )
    return Timing(horizon, t_ins, t_rs, period, sample, _start(c, d.get("start")))


def _start(c: _Ctx, value: Any) -> str | None:
    """`timing.start` as ISO 8601 with its UTC offset; MC102 for a date that does not exist."""
    if value is None:
        return None
    try:
        return wall_start(str(value)).isoformat()
    except ValueError as exc:
        c.sink.error(
            "MC102",
            f"`timing.start` {value!r} is not a date and time: {exc}",
            c.span(("timing", "start")),
            hint="e.g. `start: 2026-05-04T07:30:00+02:00` (local time and its UTC offset)",
        )
        return None


def _drone_places(
    c: _Ctx,
    d: dict[str, Any],
    p: Path,
    station_names: set[str],
    home_names: set[str],
    names: dict[str, Span],
) -> bool:
    """Whether the drone starts at a station (MC206) and its home is known (MC201)."""
    ok = True
    start = d["start"]
    if start not in station_names:
        what = "is not a station" if start in names else "is not defined"
        c.sink.error(
            "MC206",
            f"drone `{d['name']}` starts at `{start}`, which {what}",
            c.span((*p, "start")),
            hint=did_you_mean(start, station_names),
        )
        ok = False
    home = d.get("home", start)
    if home not in home_names and "home" in d:
        c.sink.error(
            "MC201",
            f"unknown home `{home}` of drone `{d['name']}`",
            c.span((*p, "home")),
            hint=did_you_mean(home, home_names),
        )
        ok = False
    return ok


def _drone_limits(c: _Ctx, d: dict[str, Any], p: Path) -> tuple[bool, Vec3, Vec3]:
    """Whether the capacity (MC207) and the velocity and acceleration limits (MC219) are
    positive, and those limits."""
    ok = True
    capacity = d["capacity"]
    if capacity < 1:
        c.sink.error(
            "MC207",
            f"drone `{d['name']}` has capacity {capacity}",
            c.span((*p, "capacity")),
            hint="a drone carries at least one diverter",
        )
        ok = False
    v_max = c.vec(d["max_velocity"], Dim.SPEED, (*p, "max_velocity"))
    a_max = c.vec(d["max_acceleration"], Dim.ACCEL, (*p, "max_acceleration"))
    for field, vec, dim in (
        ("max_velocity", v_max, Dim.SPEED),
        ("max_acceleration", a_max, Dim.ACCEL),
    ):
        least, unit = limits.MIN_DYNAMIC[dim]
        if min(vec) <= 0:
            c.sink.error(
                "MC219",
                f"drone `{d['name']}`: `{field}` must be positive on every axis",
                c.span((*p, field)),
                hint="a zero limit forbids motion on that axis",
            )
            ok = False
        elif min(vec) < least:
            c.sink.error(
                "MC219",
                f"drone `{d['name']}`: `{field}` {min(vec):g} is below {least:g} {unit}",
                c.span((*p, field)),
                hint=f"limits are SI per axis; a multirotor flies at least {least:g} {unit}",
            )
            ok = False
    return ok, v_max, a_max


def _drone(
    c: _Ctx,
    d: dict[str, Any],
    p: Path,
    stations: list[Station],
    station_names: set[str],
    home_names: set[str],
    names: dict[str, Span],
    broken: set[str],
    timing: Timing,
) -> Drone | None:
    start = d["start"]
    if start in broken:
        return None
    ok = _drone_places(c, d, p, station_names, home_names, names)
    home = d.get("home", start)
    limits_ok, v_max, a_max = _drone_limits(c, d, p)
    ok = ok and limits_ok
    ready = c.q(d.get("available_from"), Dim.TIME, (*p, "available_from"), 0.0)
    if not 0 <= ready < timing.horizon:
        c.sink.error(
            "MC208",
            f"drone `{d['name']}` is available from {ready:g} s, outside the horizon "
            f"[0, {timing.horizon:g}) s",
            c.span((*p, "available_from")),
            hint="`available_from` is a time on the mission clock, 0 or more and before "
            "`timing.horizon`",
        )
        ok = False
    if not ok:
        return None
    st = next(s for s in stations if s.name == start)
    pad = st.box.center
    if "pad" in d:
        if isinstance(d["pad"], dict):
            pad = geographic.pad_position(d["pad"], c.origin or Origin(0, 0, 0), st.box)
        else:
            pad = c.vec(d["pad"], Dim.LENGTH, (*p, "pad"))
        if not st.box.contains(pad):
            c.sink.error(
                "MC210",
                f"the pad of drone `{d['name']}` is outside station `{start}`",
                c.span((*p, "pad")),
                hint=f"pick a point inside {st.box.lo}–{st.box.hi}",
            )
            return None
    role = DroneRole(d.get("role", "active"))
    return Drone(
        d["name"],
        start,
        home,
        d["capacity"],
        v_max,
        a_max,
        pad,
        role,
        c.span(p),
        available_from=ready,
    )


def _check_pads(c: _Ctx, drones: list[Drone], safety: Safety) -> None:
    for i, a in enumerate(drones):
        for b in drones[i + 1 :]:
            dist = math.dist(a.pad, b.pad)
            if dist < safety.separation:
                c.sink.error(
                    "MC220",
                    f"drones `{a.name}` and `{b.name}` start {dist:.2f} m apart, "
                    f"closer than the separation {safety.separation:g} m",
                    b.span,
                    hint="give each drone its own `pad` inside the station",
                )


def _objective(c: _Ctx, d: dict[str, Any]) -> Objective:
    balance = d.get("balance")
    return Objective(
        ObjectiveKind(d.get("kind", "makespan")),
        c.q(balance, Dim.LENGTH, ("objective", "balance")) if balance is not None else None,
        float(d.get("energy_weight", 0.0)),
    )


def _solver(c: _Ctx, d: dict[str, Any]) -> SolverOptions:
    a = d.get("assignment") or {}
    t = d.get("trajectory") or {}
    dflt = SolverOptions()
    return SolverOptions(
        c.q(
            a.get("time_limit"),
            Dim.TIME,
            ("solver", "assignment", "time_limit"),
            dflt.assign_time_limit,
        ),
        float(a.get("gap", dflt.assign_gap)),
        int(t.get("max_iter", dflt.nlp_max_iter)),
        float(t.get("tol", dflt.nlp_tol)),
        Formulation(t.get("formulation", dflt.formulation.value)),
    )


def _export(c: _Ctx, d: dict[str, Any]) -> ExportOptions:
    dflt = ExportOptions()
    return ExportOptions(
        Firmware(d.get("firmware", dflt.firmware.value)),
        AltitudeMode(d.get("altitude_mode", dflt.altitude_mode.value)),
        c.q(d.get("cruise_speed"), Dim.SPEED, ("export", "cruise_speed"), dflt.cruise_speed),
        bool(d.get("nav_delay", dflt.nav_delay)),
        c.q(d.get("path_tolerance"), Dim.LENGTH, ("export", "path_tolerance"), dflt.path_tolerance),
    )


class _EventNode:
    """The FieldReader of an event's mapping in the mission file (MC102 a field its kind
    needs is missing, MC201 an unknown name, MC103 a quantity, MC208 a time outside the
    horizon, MC214 a negative duration); `ok` is False once a field is at fault."""

    def __init__(
        self,
        c: _Ctx,
        path: Path,
        data: dict[str, Any],
        pools: dict[Pool, set[str]],
        horizon: float,
    ) -> None:
        self.c, self.path, self.data, self.pools, self.horizon = c, path, data, pools, horizon
        self.ok = True

    def _given(self, key: str) -> bool:
        if key in self.data:
            return True
        self.c.sink.error(
            "MC102",
            f"event `{self.data['name']}` ({self.data['kind']}) needs `{key}`",
            self.c.span(self.path),
            hint=f"add `{key}:`",
        )
        self.ok = False
        return False

    def ref(self, pool: Pool, key: str | None = None) -> str:
        key = key or pool
        if not self._given(key):
            return ""
        name = str(self.data[key])
        if name not in self.pools[pool]:
            self.c.sink.error(
                "MC201",
                f"unknown {pool} `{name}` in event `{self.data['name']}`",
                self.c.span((*self.path, key)),
                hint=did_you_mean(name, self.pools[pool]),
            )
            self.ok = False
        return name

    def instant(self, key: str) -> float:
        if not self._given(key):
            return 0.0
        t = self.c.q(self.data[key], Dim.TIME, (*self.path, key))
        if not 0 <= t <= self.horizon:
            self.c.sink.error(
                "MC208",
                f"event `{self.data['name']}` at {t:g} s is outside the horizon "
                f"[0, {self.horizon:g}] s",
                self.c.span((*self.path, key)),
            )
            self.ok = False
        return t

    def optional_instant(self, key: str) -> float | None:
        return self.instant(key) if key in self.data else None

    def duration(self, key: str) -> float:
        if not self._given(key):
            return 0.0
        seconds = self.c.q(self.data[key], Dim.TIME, (*self.path, key))
        if seconds < 0:
            self.c.sink.error(
                "MC214",
                f"the {key} of event `{self.data['name']}` must not be negative",
                self.c.span((*self.path, key)),
                hint=f"a {key} is seconds, 0 or more",
            )
            self.ok = False
        return seconds

    def choice(self, key: str, default: C) -> C:
        return type(default)(self.data.get(key, default.value))


def _events(
    c: _Ctx,
    items: list[dict[str, Any]],
    declare: Callable[[str, Path], bool],
    drones: list[Drone],
    targets: list[Target],
    stations: list[Station],
    timing: Timing,
) -> tuple[Event, ...]:
    """The events of the mission file, each read by its kind (`missionc.ir.events`)."""
    out: list[Event] = []
    pools: dict[Pool, set[str]] = {
        "drone": {d.name for d in drones},
        "target": {t.name for t in targets},
        "station": {s.name for s in stations},
    }
    for i, d in enumerate(items):
        p: Path = ("events", i)
        ok = declare(d["name"], p)
        node = _EventNode(c, p, d, pools, timing.horizon)
        event = BY_NAME[d["kind"]].read(d["name"], node, c.span(p))
        if ok and node.ok:
            out.append(event)
    return tuple(out)


def _check_horizon(
    c: _Ctx,
    drones: list[Drone],
    targets: list[Target],
    stations: list[Station],
    timing: Timing,
    mission: str,
) -> None:
    """MC209: a target no active drone can reach, hold and leave to a station within T_N
    (counting from the drone's `available_from`)."""
    active = [d for d in drones if d.role is DroneRole.ACTIVE] or drones
    if not targets or not stations:
        return
    centres = np.array([t.box.center for t in targets], dtype=np.float64)
    homes = np.array([s.box.center for s in stations], dtype=np.float64)
    best = np.full(len(targets), math.inf)
    for d in active:  # all targets at once: the leg-time estimate takes arrays
        v, a = np.asarray(d.v_max), np.asarray(d.a_max)
        go = axis_time(centres - np.asarray(d.pad), v, a)
        back = axis_time(homes[None, :, :] - centres[:, None, :], v, a).min(axis=1)
        best = np.minimum(best, d.available_from + go + timing.t_install + back)
    k = int(np.argmax(best))
    need, target = float(best[k]), targets[k]
    if target is not None and need > timing.horizon:
        late = "wait until a drone is available, " if any(d.available_from for d in active) else ""
        c.sink.error(
            "MC209",
            f"target `{target.name}` needs at least {need:.1f} s ({late}fly there, "
            f"install, fly to a station) but the horizon is {timing.horizon:g} s",
            c.span(("timing", "horizon")),
            hint=f"raise `timing.horizon` to more than {math.ceil(need)} s or move a "
            "station closer",
        )
