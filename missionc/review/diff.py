"""What changed between two builds of a mission: plan, flights, verdict, artefacts.

Input: two builds read from their files (`BuildData`) and the tolerances below which a
difference is float noise. Output: a frozen `BuildDiff`: targets that moved to another
drone or sortie, sorties added or removed, times that shifted, makespan and distance before
and after; per drone the largest position difference over time and when, and the time shift
of each installation; per named clause the robustness before and after, flagged when it got
worse or became violated; the files added, removed or changed, with the items of each
mission file that changed side by side; and the same for each sub-build (a replan, a
contingency row). `BuildDiff.changed` is False when nothing changed beyond the tolerances.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from missionc.ir.plan import Plan
from missionc.review.build_data import BuildData, FloatArray
from missionc.review.build_files import is_derived, own_files, sub_builds
from missionc.review.mission_items import ItemChange, item_changes

MANIFEST_DECISIONS = ("plan", "verification", "artefacts", "replan", "replans", "contingencies")
"""Manifest sections compared by the sections of the diff (not field by field)."""
MEANINGFUL_FIELDS = ("export.",)
"""Other manifest fields whose change matters on its own (the others, such as the source's
sha256 or a solver's gap, are reported but follow from the rest)."""


POSITION_TOLERANCE = 0.01
TIME_TOLERANCE = 0.01


@dataclass(frozen=True, slots=True)
class Tolerances:
    """Differences up to these are float noise: metres (positions, distances, robustness)
    and seconds (times; also the parameters of mission items)."""

    position: float = POSITION_TOLERANCE
    time: float = TIME_TOLERANCE


@dataclass(frozen=True, slots=True)
class TargetMove:
    """A target installed by another sortie (`drone#k`; None: not in that plan)."""

    target: str
    old: str | None
    new: str | None


@dataclass(frozen=True, slots=True)
class SortieShift:
    """A field of a sortie that changed: a time (s) or a station."""

    sortie: str
    field: str
    old: float | str
    new: float | str


@dataclass(frozen=True, slots=True)
class PlanDiff:
    moved: tuple[TargetMove, ...]
    added_sorties: tuple[str, ...]
    removed_sorties: tuple[str, ...]
    shifted: tuple[SortieShift, ...]
    makespan: tuple[float, float]
    total_distance: tuple[float, float]
    makespan_changed: bool
    distance_changed: bool

    @property
    def changed(self) -> bool:
        return bool(
            self.moved
            or self.added_sorties
            or self.removed_sorties
            or self.shifted
            or self.makespan_changed
            or self.distance_changed
        )


@dataclass(frozen=True, slots=True)
class DroneFlightDiff:
    """The largest distance between a drone's old and new position, when, and the first time
    they differ beyond the tolerance (None: within it all along). A drone in one build only
    has no distance."""

    drone: str
    in_old: bool
    in_new: bool
    max_distance: float | None
    at_time: float | None
    first_time: float | None


@dataclass(frozen=True, slots=True)
class InstallShift:
    """A target installed at another time: the start of its hold before and after (s)."""

    target: str
    old: float
    new: float

    @property
    def shift(self) -> float:
        return self.new - self.old


@dataclass(frozen=True, slots=True)
class FlightDiff:
    drones: tuple[DroneFlightDiff, ...]
    installs: tuple[InstallShift, ...]
    tolerance: float

    @property
    def changed(self) -> bool:
        return bool(self.installs) or any(
            not (d.in_old and d.in_new) or (d.first_time is not None) for d in self.drones
        )


@dataclass(frozen=True, slots=True)
class ClauseDiff:
    """A named clause's exact robustness before and after (m; None: vacuous, +∞, or absent
    when `in_old`/`in_new` is False) and its worst time."""

    name: str
    old: float | None
    new: float | None
    old_time: float | None
    new_time: float | None
    in_old: bool
    in_new: bool
    worse: bool
    violated: bool
    """The new robustness is below ε and the old one was not."""


@dataclass(frozen=True, slots=True)
class VerdictDiff:
    satisfied: tuple[bool, bool]
    robustness: tuple[float | None, float | None]
    epsilon: tuple[float, float]
    clauses: tuple[ClauseDiff, ...]
    """Only the clauses that changed beyond the position tolerance (or appeared)."""

    @property
    def changed(self) -> bool:
        return self.satisfied[0] != self.satisfied[1] or bool(self.clauses)


@dataclass(frozen=True, slots=True)
class FileDiff:
    """A file added, removed or changed; `meaningful` is False when its change is float
    noise within the tolerances or follows from the other sections (a picture, the log)."""

    path: str
    status: str
    meaningful: bool
    items: tuple[ItemChange, ...] = ()
    fields: tuple[tuple[str, str, str], ...] = ()
    """For `manifest.json`: (field, old, new) outside the plan and the verdict."""


@dataclass(frozen=True, slots=True)
class ArtefactDiff:
    files: tuple[FileDiff, ...]

    @property
    def changed(self) -> bool:
        return any(f.meaningful for f in self.files)


@dataclass(frozen=True, slots=True)
class SubBuildDiff:
    """A sub-build (`replan/<event>`, `contingencies/<row>`) in both builds (`diff`), or in one."""

    folder: str
    status: str
    diff: BuildDiff | None = None

    @property
    def changed(self) -> bool:
        return self.status != "both" or (self.diff is not None and self.diff.changed)


@dataclass(frozen=True, slots=True)
class BuildDiff:
    old: str
    new: str
    mission: tuple[str, str]
    tolerances: Tolerances
    plan: PlanDiff
    flights: FlightDiff
    verdict: VerdictDiff
    artefacts: ArtefactDiff
    sub_builds: tuple[SubBuildDiff, ...]

    @property
    def changed(self) -> bool:
        return (
            self.mission[0] != self.mission[1]
            or self.plan.changed
            or self.flights.changed
            or self.verdict.changed
            or self.artefacts.changed
            or any(s.changed for s in self.sub_builds)
        )


def sortie_label(drone: str, index: int) -> str:
    return f"{drone}#{index}"


def _installs(plan: Plan) -> dict[str, tuple[str, float]]:
    """target → (drone#k, start of its hold)."""
    return {v.target: (sortie_label(d, k), v.start) for d, k, v in plan.visits()}


def plan_diff(old: Plan, new: Plan, tol: Tolerances) -> PlanDiff:
    """Targets moved, sorties added, removed or retimed, makespan and distance."""
    a, b = _installs(old), _installs(new)
    moved = tuple(
        TargetMove(t, a[t][0] if t in a else None, b[t][0] if t in b else None)
        for t in sorted(set(a) | set(b))
        if (a.get(t) or ("",))[0] != (b.get(t) or ("",))[0]
    )
    sa = {sortie_label(s.drone, s.index): s for p in old.drones for s in p.sorties}
    sb = {sortie_label(s.drone, s.index): s for p in new.drones for s in p.sorties}
    shifted: list[SortieShift] = []
    for key in sorted(set(sa) & set(sb)):
        x, y = sa[key], sb[key]
        for name in ("takeoff", "land", "refill_end"):
            u, v = float(getattr(x, name)), float(getattr(y, name))
            if abs(u - v) > tol.time:
                shifted.append(SortieShift(key, name, u, v))
        for name in ("start_station", "end_station"):
            if getattr(x, name) != getattr(y, name):
                shifted.append(SortieShift(key, name, getattr(x, name), getattr(y, name)))
    return PlanDiff(
        moved=moved,
        added_sorties=tuple(sorted(set(sb) - set(sa))),
        removed_sorties=tuple(sorted(set(sa) - set(sb))),
        shifted=tuple(shifted),
        makespan=(old.makespan, new.makespan),
        total_distance=(old.total_distance, new.total_distance),
        makespan_changed=not _close(old.makespan, new.makespan, tol.time),
        distance_changed=not _close(old.total_distance, new.total_distance, tol.position),
    )


def _close(a: float, b: float, tol: float) -> bool:
    if math.isfinite(a) and math.isfinite(b):
        return abs(a - b) <= tol
    return a == b


def _on_grid(times: FloatArray, pos: FloatArray, grid: FloatArray) -> FloatArray:
    """Positions at `grid` (a drone holds its last position after its horizon)."""
    if len(times) == len(grid) and np.array_equal(times, grid):
        return pos
    return np.stack([np.interp(grid, times, pos[:, k]) for k in range(3)], axis=1)


def flight_diff(old: BuildData, new: BuildData, tol: Tolerances) -> FlightDiff:
    """Per drone, the largest distance between the old and the new flight, over time."""
    ta, pa = old.flights
    tb, pb = new.flights
    step = min(old.sample_period, new.sample_period)
    end = max(float(ta[-1]), float(tb[-1]))
    grid = ta if np.array_equal(ta, tb) else np.arange(0.0, end + step / 2, step)
    drones: list[DroneFlightDiff] = []
    for d in sorted(set(pa) | set(pb)):
        if d not in pa or d not in pb:
            drones.append(DroneFlightDiff(d, d in pa, d in pb, None, None, None))
            continue
        dist = np.linalg.norm(_on_grid(tb, pb[d], grid) - _on_grid(ta, pa[d], grid), axis=1)
        k = int(np.argmax(dist))
        over = np.nonzero(dist > tol.position)[0]
        drones.append(
            DroneFlightDiff(
                d,
                True,
                True,
                float(dist[k]),
                float(grid[k]),
                float(grid[over[0]]) if len(over) else None,
            )
        )
    a, b = _installs(old.plan), _installs(new.plan)
    installs = tuple(
        InstallShift(t, a[t][1], b[t][1])
        for t in sorted(set(a) & set(b))
        if abs(b[t][1] - a[t][1]) > tol.time
    )
    return FlightDiff(tuple(drones), installs, tol.position)


def _rho(clause: Mapping[str, Any] | None) -> float:
    """Robustness of a manifest clause; null is vacuous (+∞)."""
    if clause is None or clause.get("robustness") is None:
        return math.inf
    return float(clause["robustness"])


def verdict_diff(old: BuildData, new: BuildData, tol: Tolerances) -> VerdictDiff:
    """Robustness per named clause before and after, the clauses that changed."""
    va, vb = old.manifest["verification"], new.manifest["verification"]
    ca, cb = va["clauses"], vb["clauses"]
    eps = float(vb["epsilon"])
    clauses: list[ClauseDiff] = []
    for name in sorted(set(ca) | set(cb)):
        x, y = ca.get(name), cb.get(name)
        ra, rb = _rho(x), _rho(y)
        if x is not None and y is not None and _close(ra, rb, tol.position):
            continue
        clauses.append(
            ClauseDiff(
                name=name,
                old=None if x is None else x.get("robustness"),
                new=None if y is None else y.get("robustness"),
                old_time=None if x is None else x.get("worst_time"),
                new_time=None if y is None else y.get("worst_time"),
                in_old=x is not None,
                in_new=y is not None,
                worse=x is not None and y is not None and rb < ra - tol.position,
                violated=y is not None and rb < eps and (x is None or ra >= float(va["epsilon"])),
            )
        )
    return VerdictDiff(
        satisfied=(bool(va["satisfied"]), bool(vb["satisfied"])),
        robustness=(va.get("robustness"), vb.get("robustness")),
        epsilon=(float(va["epsilon"]), eps),
        clauses=tuple(clauses),
    )


def _flat(doc: Any, prefix: str = "") -> dict[str, str]:
    """`a.b.c` → canonical text of each leaf of a JSON document."""
    out: dict[str, str] = {}
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    if isinstance(doc, list) and doc:
        for i, v in enumerate(doc):
            out.update(_flat(v, f"{prefix.rstrip('.')}[{i}]."))
        return out
    return {prefix.rstrip("."): json.dumps(doc, sort_keys=True)}


def manifest_fields(old: bytes, new: bytes) -> tuple[tuple[str, str, str], ...]:
    """Manifest fields outside the sections the diff compares by meaning."""
    a, b = json.loads(old), json.loads(new)
    for key in MANIFEST_DECISIONS:
        a.pop(key, None)
        b.pop(key, None)
    fa, fb = _flat(a), _flat(b)
    return tuple(
        (k, fa.get(k, "absent"), fb.get(k, "absent"))
        for k in sorted(set(fa) | set(fb))
        if fa.get(k) != fb.get(k)
    )


def _file_diff(path: str, old: bytes, new: bytes, tol: Tolerances) -> FileDiff:
    if path.endswith(".waypoints"):
        try:
            items = item_changes(old, new, tol.position, tol.time)
        except (ValueError, UnicodeDecodeError) as exc:  # edited by hand, truncated
            return FileDiff(
                path, "changed", True, fields=(("text", "QGC WPL", f"unreadable: {exc}"),)
            )
        return FileDiff(path, "changed", bool(items), items=items)
    if path == "manifest.json":
        fields = manifest_fields(old, new)
        meaningful = any(f.startswith(MEANINGFUL_FIELDS) for f, _a, _b in fields)
        return FileDiff(path, "changed", meaningful, fields=fields)
    # the log, dense samples, state, QGC plans (same items as their .waypoints), pictures:
    # their change is the plan's, the flights' or the verdict's, compared above
    return FileDiff(path, "changed", False)


def artefact_diff(old: BuildData, new: BuildData, tol: Tolerances) -> ArtefactDiff:
    """The build's own files (sub-builds apart) added, removed or changed."""
    a, b = set(own_files(old.files)), set(own_files(new.files))
    out: list[FileDiff] = []
    for rel in sorted(a | b):
        if rel not in b:
            out.append(FileDiff(rel, "removed", not is_derived(rel)))
        elif rel not in a:
            out.append(FileDiff(rel, "added", not is_derived(rel)))
        else:
            x, y = old.files[rel], new.files[rel]
            if x != y:
                out.append(_file_diff(rel, x, y, tol))
    return ArtefactDiff(tuple(out))


def diff_builds(old: BuildData, new: BuildData, tol: Tolerances = Tolerances()) -> BuildDiff:
    """Everything that changed from `old` to `new`, and in their sub-builds."""
    subs: list[SubBuildDiff] = []
    sa, sb = set(sub_builds(old.files)), set(sub_builds(new.files))
    for folder in sorted(sa | sb):
        if folder not in sb:
            subs.append(SubBuildDiff(folder, "removed"))
        elif folder not in sa:
            subs.append(SubBuildDiff(folder, "added"))
        else:
            subs.append(
                SubBuildDiff(
                    folder, "both", diff_builds(old.sub_build(folder), new.sub_build(folder), tol)
                )
            )
    return BuildDiff(
        old=old.where,
        new=new.where,
        mission=(old.mission, new.mission),
        tolerances=tol,
        plan=plan_diff(old.plan, new.plan, tol),
        flights=flight_diff(old, new, tol),
        verdict=verdict_diff(old, new, tol),
        artefacts=artefact_diff(old, new, tol),
        sub_builds=tuple(subs),
    )
