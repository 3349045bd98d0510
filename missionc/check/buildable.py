"""What `build` needs that the schema and the resolver do not check: every value a later
stage would reject or could not carry is rejected at `check`, where it is written.

Input: schema-valid mission data and its SourceMap (`before_resolve`: how many objects, and
values that would make resolution itself slow or meaningless), or the resolved Mission
(`after_resolve`: values the solvers and the export cannot use). Output: diagnostics, each
at the offending value:

- MC240 more drones, towers, targets, obstacles or events than `limits` allows, counted
  before a power line is generated (`line_problems`, from its spans, spacing and piece);
- MC217 a negative clearance or a wire piece that is not positive;
- MC241 a drone named like a folder of the build folder (its files would mix with them);
- MC207 a capacity beyond `limits.MAX_CAPACITY`;
- MC214 a motion or sample period too short, or more samples than the verifier can hold;
- MC503 a path tolerance finer than the mission files can be written;
- MC103 a solver setting out of the range the solvers take.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

from missionc.check import powerline
from missionc.diagnostics import Diagnostic
from missionc.ir.mission import Mission
from missionc.syntax import limits
from missionc.syntax.yaml_source import Path, SourceMap
from missionc.vehicle.autopilot_path import COORDINATE_RESOLUTION

BUILD_FOLDERS = frozenset({"contingencies", "ir", "pictures", "replan", "source", "state"})
"""The folders of a build folder; each drone has a folder of its own beside them."""

MAX_EVENTS = 100
"""Events of the mission file: the build replans each one (a solve per event)."""

MAX_NLP_ITERATIONS = 100_000
"""IPOPT's `max_iter` is a C int; beyond 100,000 iterations a solve is not converging."""

_COUNTS: tuple[tuple[Path, int, str], ...] = (
    (("drones",), limits.MAX_DRONES, "drones"),
    (("powerline", "towers"), limits.MAX_TOWERS, "towers"),
    (("targets",), limits.MAX_TARGETS, "targets"),
    (("obstacles",), limits.MAX_OBSTACLES, "obstacles"),
    (("events",), MAX_EVENTS, "events"),
)


def _at(data: dict[str, Any], path: Path) -> Any:
    node: Any = data
    for key in path:
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def too_many(what: str, count: int, limit: int, span: Any) -> Diagnostic:
    """MC240: `count` objects of a kind where at most `limit` are allowed."""
    return Diagnostic(
        "MC240",
        f"the mission has {count:,} {what}, more than the {limit:,} missionc builds",
        span,
        "split the work into several missions (one per day, per crew or per section of line)",
    )


def _counts(data: dict[str, Any], smap: SourceMap) -> list[Diagnostic]:
    out = []
    for path, limit, what in _COUNTS:
        items = _at(data, path)
        if isinstance(items, list) and len(items) > limit:
            out.append(too_many(what, len(items), limit, smap.span(path, key=True)))
    return out


def _drones(data: dict[str, Any], smap: SourceMap) -> list[Diagnostic]:
    out = []
    for i, d in enumerate(data.get("drones") or []):
        p: Path = ("drones", i)
        if d["name"] in BUILD_FOLDERS:
            out.append(
                Diagnostic(
                    "MC241",
                    f"a drone may not be named `{d['name']}`: the build folder has a folder "
                    "of that name, and each drone's mission files go in a folder named after it",
                    smap.span((*p, "name")),
                    "pick another name; reserved: " + ", ".join(sorted(BUILD_FOLDERS)),
                )
            )
        if d["capacity"] > limits.MAX_CAPACITY:
            out.append(
                Diagnostic(
                    "MC207",
                    f"drone `{d['name']}` has capacity {_count(d['capacity'])}, more than "
                    f"{limits.MAX_CAPACITY}",
                    smap.span((*p, "capacity")),
                    "capacity is diverters carried per sortie: a few",
                )
            )
    return out


def _count(n: int) -> str:
    text = str(n) if n < 10**30 else f"of {len(str(n))} digits"
    return text


def before_resolve(data: dict[str, Any], smap: SourceMap) -> list[Diagnostic]:
    """Counts, names and capacities of schema-valid `data` (see the module docstring)."""
    return [*_counts(data, smap), *_drones(data, smap)]


def _timing(m: Mission, smap: SourceMap) -> list[Diagnostic]:
    t = m.timing
    at = ("timing",)
    out = []
    if t.period < limits.MIN_PERIOD:
        out.append(
            Diagnostic(
                "MC214",
                f"the motion period {t.period:g} s is shorter than {limits.MIN_PERIOD:g} s",
                smap.span((*at, "period")),
                "an autopilot follows waypoints a period apart: 1 s is usual",
            )
        )
    elif t.sample_period < limits.MIN_SAMPLE:
        out.append(
            Diagnostic(
                "MC214",
                f"the sample period {t.sample_period:g} s is shorter than {limits.MIN_SAMPLE:g} s",
                smap.span((*at, "sample")),
                "pick a sample period such as period/20",
            )
        )
    elif t.period / t.sample_period > limits.MAX_SAMPLES_PER_PERIOD * (1 + 1e-9):
        out.append(
            Diagnostic(
                "MC214",
                f"{t.period / t.sample_period:.0f} samples per motion period, more than "
                f"{limits.MAX_SAMPLES_PER_PERIOD}",
                smap.span((*at, "sample")),
                "pick a sample period such as period/20",
            )
        )
    elif t.horizon / t.sample_period > limits.MAX_SAMPLES:
        out.append(
            Diagnostic(
                "MC214",
                f"the horizon holds {t.horizon / t.sample_period:,.0f} samples, more than "
                f"{limits.MAX_SAMPLES:,}",
                smap.span((*at, "horizon")),
                "shorten the horizon or lengthen `timing.sample`",
            )
        )
    return out


def _export(m: Mission, smap: SourceMap) -> list[Diagnostic]:
    e = m.export
    out = []
    if e.path_tolerance < COORDINATE_RESOLUTION:
        out.append(
            Diagnostic(
                "MC503",
                f"export.path_tolerance {e.path_tolerance:g} m is finer than mission "
                f"coordinates can be written ({COORDINATE_RESOLUTION:g} m: 1e-7 degree, "
                "millimetre altitudes)",
                smap.span(("export", "path_tolerance")),
                f"use a path tolerance of at least {COORDINATE_RESOLUTION:g} m",
            )
        )
    if e.cruise_speed <= 0:
        out.append(
            Diagnostic(
                "MC219",
                f"export.cruise_speed {e.cruise_speed:g} m/s must be positive",
                smap.span(("export", "cruise_speed")),
                "the speed QGroundControl shows for the mission, e.g. 2 m/s",
            )
        )
    return out


def _solver(m: Mission, smap: SourceMap) -> list[Diagnostic]:
    if m.solver.nlp_max_iter <= MAX_NLP_ITERATIONS:
        return []
    return [
        Diagnostic(
            "MC103",
            f"solver.trajectory.max_iter is {_count(m.solver.nlp_max_iter)}, more than "
            f"{MAX_NLP_ITERATIONS:,}",
            smap.span(("solver", "trajectory", "max_iter")),
            "a few thousand iterations are plenty (the default is "
            "what `missionc check --emit-ir mission` shows)",
        )
    ]


def after_resolve(m: Mission, smap: SourceMap) -> list[Diagnostic]:
    """Timing, export and solver values of the resolved mission `m`."""
    return [*_timing(m, smap), *_export(m, smap), *_solver(m, smap)]


def _line_negative(spec: powerline.LineSpec, smap: SourceMap) -> list[Diagnostic]:
    base: Path = ("powerline",)
    out = []
    if spec.clearance < 0:
        out.append(
            Diagnostic(
                "MC217",
                f"the clearance {spec.clearance:g} m is negative",
                smap.span((*base, "clearance")),
                "the clearance is the margin kept around towers and wires, 0 or more",
            )
        )
    if spec.wire_piece is not None and spec.wire_piece <= 0:
        out.append(
            Diagnostic(
                "MC217",
                f"the wire piece {spec.wire_piece:g} m is not positive",
                smap.span((*base, "wire_piece")),
                "wires are approximated by boxes this long: 5 m is usual",
            )
        )
    return out


def line_problems(
    spec: powerline.LineSpec, smap: SourceMap, given: tuple[int, int] = (0, 0)
) -> list[Diagnostic]:
    """MC217 for a clearance or wire piece the generator cannot use, MC240 when the line
    would make more targets, obstacles or wire points than `limits` allows together with the
    `given` (targets, obstacles) the file lists; counted before anything is generated."""
    out = _line_negative(spec, smap)
    if out or len(spec.towers) < 2:
        return out
    base: Path = ("powerline",)
    length = sum(
        math.hypot(b.base[0] - a.base[0], b.base[1] - a.base[1])
        for a, b in itertools.pairwise(spec.towers)
    )
    spans, wires = len(spec.towers) - 1, len(spec.wires)
    every = spec.wires + spec.conductors
    sag = max((abs(w.sag) for w in every), default=0.0)
    fit = math.sqrt(sag / powerline.WIRE_FIT) + 1
    per_length = 1 / spec.wire_piece if spec.wire_piece else 0.0
    rough = (  # floats: at most 10 times the exact counts' size when those are small
        wires * (length / spec.spacing + spans),
        len(spec.towers) * (1 + len(every))
        + len(every) * (length * per_length + spans * fit)
        + spans,
        len(every) * (length / 5.0 + 2 * spans),
    )
    caps = (limits.MAX_TARGETS, limits.MAX_OBSTACLES, limits.MAX_WIRE_POINTS)
    if all(r <= 10 * cap for r, cap in zip(rough, caps, strict=True)):
        n = powerline.sizes(spec)
        counts: tuple[float, ...] = (n.targets, n.obstacles, n.wire_points)
    else:
        counts = rough
    names = ("targets", "obstacles (towers, cross-arms, wire pieces, ground)", "wire points")
    at = ("spacing", "wire_piece" if spec.wire_piece else "towers", "towers")
    for count, extra, cap, what, key in zip(counts, (*given, 0), caps, names, at, strict=True):
        if count + extra > cap:
            amount = f"{count + extra:,.0f}" if math.isfinite(count) else "unboundedly many"
            out.append(
                Diagnostic(
                    "MC240",
                    f"the power line ({length:,.0f} m of line, {wires} wire(s), spacing "
                    f"{spec.spacing:g} m) makes {amount} {what}, more than the {cap:,} "
                    "missionc builds",
                    smap.span((*base, key), key=key == "towers"),
                    "check the spacing and the tower positions, or split the line into "
                    "several missions",
                )
            )
    return out
