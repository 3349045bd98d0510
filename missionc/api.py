"""Library entry points behind the CLI: check(), build() → typed results.

Each function raises `MissionError` for invalid or unsatisfiable missions.
"""

from __future__ import annotations

import dataclasses
import json
import math
import platform
import posixpath
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from missionc import __version__
from missionc.cache import Cache
from missionc.check.mission_file import load_mission, read_inputs, read_source
from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.dump import dump_ir
from missionc.ir.mission import Mission
from missionc.ir.stl import Spec
from missionc.ir.verdict import Verdict
from missionc.output import differences, write_atomically
from missionc.output.folder import mission_lock, os_problem
from missionc.pipeline import BuildContext, BuildOptions, BuildState, run
from missionc.summary import summarise

if TYPE_CHECKING:
    from missionc.replan.contingency import ContingencyMode

IR_KINDS = ("mission", "stl", "plan", "trajectory")


@dataclass(frozen=True)
class CheckResult:
    mission: Mission
    summary: str
    warnings: tuple[Diagnostic, ...]


def check(path: str | Path) -> CheckResult:
    """Load and check one mission file."""
    mission = load_mission(path)
    return CheckResult(mission, summarise(mission), ())


def check_json(r: CheckResult) -> dict[str, object]:
    """A checked mission in a few numbers (`missionc check --format json`)."""
    m = r.mission
    return {
        "mission": m.name,
        "file": m.source_file,
        "source_sha256": m.source_sha256,
        "inputs": [{"path": i.path, "sha256": i.sha256} for i in m.inputs],
        "drones": [d.name for d in m.drones],
        "targets": len(m.targets),
        "stations": [s.name for s in m.stations],
        "obstacles": len(m.obstacles),
        "origin": {"lat": m.origin.lat, "lon": m.origin.lon, "alt": m.origin.alt},
        "start": m.timing.start,
        "summary": r.summary,
    }


def parse_emit_ir(value: str, allowed: Sequence[str]) -> tuple[str, ...]:
    kinds = tuple(k.strip() for k in value.split(",") if k.strip())
    for k in kinds:
        if k not in allowed:
            raise click.BadParameter(
                f"unknown IR `{k}`; choose from {', '.join(allowed)}", param_hint="--emit-ir"
            )
    return kinds


def emit_ir(mission: Mission, kind: str) -> str:
    """Canonical text of an intermediate form computed from the mission alone."""
    if kind == "mission":
        return dump_ir(mission).decode("utf-8")
    if kind == "stl":
        from missionc.stl.lower import lower

        return spec_text(lower(mission))
    raise ValueError(f"IR `{kind}` needs a build")


def spec_text(spec: Spec) -> str:
    """The STL spec as text (`missionc.stl.format`) followed by its canonical JSON."""
    from missionc.canonical import canonical_json
    from missionc.stl.format import format_spec, spec_to_json

    text = format_spec(spec)
    return (
        text
        + ("\n" if not text.endswith("\n") else "")
        + canonical_json(spec_to_json(spec), indent=2).decode("utf-8")
    )


def result_json(r: BuildResult) -> dict[str, object]:
    """A build's outcome as JSON-ready data (`missionc build --format json`)."""
    v = r.verdict
    return {
        "mission": r.mission,
        "folder": str(r.folder),
        "verified": bool(v is not None and v.satisfied),
        "robustness": v.robustness if v is not None and math.isfinite(v.robustness) else None,
        "epsilon": v.epsilon if v is not None else None,
        "timings_s": {k: round(t, 3) for k, t in r.timings.items()},
        "stale": list(r.stale),
        "replans": list(r.replans),
        "warnings": [
            {"code": d.code, "message": d.message, "span": str(d.span) if d.span else None}
            for d in r.warnings
        ],
    }


@dataclass(frozen=True)
class BuildResult:
    mission: str
    folder: Path
    verdict: Verdict | None
    timings: dict[str, float]
    stale: tuple[str, ...] = ()
    replans: tuple[str, ...] = ()
    """One line per event of the mission file: what its replan did, or why it failed."""
    warnings: tuple[Diagnostic, ...] = ()
    contingencies: str | None = None
    changes: str | None = None
    """With `check_only` and stale files: what changed, as `missionc diff` says it."""
    files: Mapping[str, bytes] | None = field(default=None, repr=False)
    """The artefacts of a build not yet delivered (`build(..., deliver=False)`)."""


@dataclass(frozen=True)
class Source:
    """A mission file read where the build was asked for (a cluster's client): the path as
    given (diagnostics and artefacts name it so), its absolute path, its text, and its bytes
    with those of the files it names (a tower CSV), by their path relative to its folder."""

    path: str
    resolved: str
    text: str
    inputs: Mapping[str, bytes] = field(default_factory=dict)


def read_mission_source(path: str | Path) -> Source:
    """The `Source` of a mission file and of the files it names (MC105 when it cannot be
    read as UTF-8; any other problem is found again, and reported, by its build)."""
    text, _sha = read_source(path)
    return Source(str(path), str(Path(path).resolve()), text, read_inputs(path))


def _event_replans(
    state: BuildState, ctx: BuildContext
) -> tuple[dict[str, bytes], list[str], list[Diagnostic], dict[str, object]]:
    """Replan builds for the events of the mission file, under replan/<event>/. A replan that
    fails is a warning with its diagnostics: the nominal build stands on its own. Also the
    manifest's `replans` section (per event: folder, verdict, or the code that stopped it)."""
    from missionc.diagnostics import Severity
    from missionc.replan import replan_files, replan_folder

    assert state.mission and state.plan and state.trajectory
    files: dict[str, bytes] = {}
    lines: list[str] = []
    warnings: list[Diagnostic] = []
    section: dict[str, object] = {}
    start = time.perf_counter()
    for event in state.mission.events:
        ctx.progress(f"replan {event.name}")
        try:
            result, out = replan_files(
                state.mission, state.plan, state.trajectory, event, tool_version=__version__
            )
        except MissionError as exc:
            lines.append(f"event {event.name}: cannot replan ({exc.diagnostics[0].code})")
            warnings.extend(
                dataclasses.replace(d, severity=Severity.WARNING) for d in exc.diagnostics
            )
            code = exc.diagnostics[0].code if exc.diagnostics else None
            section[event.name] = {
                "folder": None,
                "satisfied": False,
                "robustness": None,
                "code": code,
            }
            continue
        folder = replan_folder(event)
        files.update({f"{folder}/{rel}": data for rel, data in out.items()})
        lines.append(result.summary())
        rho = result.verdict.robustness
        section[event.name] = {
            "folder": folder,
            "satisfied": result.verdict.satisfied,
            "robustness": rho if math.isfinite(rho) else None,
            "code": None,
        }
    ctx.timings["replan"] = time.perf_counter() - start
    ok = sum(1 for v in section.values() if isinstance(v, dict) and v.get("satisfied"))
    ctx.done("replan", ctx.timings["replan"], f"{len(section)} event(s), {ok} verified")
    return files, lines, warnings, section


def _ir_files(state: BuildState, kinds: Sequence[str]) -> dict[str, bytes]:
    out: dict[str, bytes] = {}
    for kind in kinds:
        if kind == "mission" and state.mission is not None:
            out["ir/mission.json"] = dump_ir(state.mission)
        elif kind == "stl" and state.spec is not None:
            out["ir/stl.txt"] = spec_text(state.spec).encode("utf-8")
        elif kind == "stl" and state.mission is not None:  # stopped before the lower stage
            out["ir/stl.txt"] = emit_ir(state.mission, "stl").encode("utf-8")
        elif kind == "plan" and state.plan is not None:
            from missionc.assign import plan_to_json
            from missionc.canonical import canonical_json

            out["ir/plan.json"] = canonical_json(plan_to_json(state.plan), indent=2)
        elif kind == "trajectory" and state.trajectory is not None:
            out["ir/trajectory.json"] = dump_ir(state.trajectory)
    return out


def _review_views(files: dict[str, bytes], ctx: BuildContext) -> dict[str, bytes]:
    """`pictures/` and `report.html` of the build and of its event replans."""
    ctx.progress("pictures and report")
    start = time.perf_counter()  # matplotlib's import included: a build pays it once
    from missionc.review.views import build_views

    views = build_views(files)
    ctx.timings["review"] = time.perf_counter() - start
    ctx.done("review", ctx.timings["review"], f"{len(views)} files")
    return views


def plan_json(path: str | Path, options: BuildOptions) -> str:
    """Load and assign one mission; the Plan IR as canonical JSON text."""
    from missionc.assign import plan_to_json
    from missionc.canonical import canonical_json

    ctx = BuildContext(dataclasses.replace(options, stop_after="assign"))
    state = run(path, ctx)
    assert state.plan is not None
    return canonical_json(plan_to_json(state.plan), indent=2).decode("utf-8")


def _versions() -> dict[str, str]:
    out = {"missionc": __version__, "python": sys.version.split()[0]}
    for dist in ("casadi", "highspy", "mcap", "numpy", "pymap3d", "pymavlink", "pyomo"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "absent"
    return out


def _contingencies(
    state: BuildState,
    ctx: BuildContext,
    contingencies: ContingencyMode | bool,
    jobs: int,
) -> tuple[str, dict[str, bytes], dict[str, object]]:
    """The contingency table of the build: its text, the files of its verified replans
    (under contingencies/) and the manifest's `contingencies` section."""
    from missionc.replan import ContingencyMode
    from missionc.replan import contingencies as contingency_table

    assert state.mission and state.plan and state.trajectory
    ctx.progress("contingencies")
    start = time.perf_counter()
    mode = contingencies if isinstance(contingencies, ContingencyMode) else ContingencyMode.REPLAN
    table, files = contingency_table(
        state.mission,
        state.plan,
        state.trajectory,
        mode=mode,
        jobs=jobs,
        tool_version=__version__,
    )
    ctx.timings["contingencies"] = time.perf_counter() - start
    ctx.done("contingencies", ctx.timings["contingencies"], f"{len(files)} files")
    return table.text(), files, table.to_json()


def _build_results(source: str, mission: str, ctx: BuildContext) -> bytes:
    """`build_results.json`: the copy of the mission file (relative to the folder), the wall
    time of each stage, versions and host, the jobs and the cache's hits and misses (the one
    file that differs between identical builds; nothing reads it back)."""
    results = {
        "mission": mission,
        "source": source,
        "timings_s": {k: round(v, 3) for k, v in ctx.timings.items()},
        "jobs": ctx.jobs,
        "cache": ctx.cache.stats.to_json() if ctx.cache is not None else None,
        "versions": _versions(),
        "host": {
            "node": platform.node(),
            "platform": platform.platform(),
            "processor": platform.machine(),
        },
    }
    return (json.dumps(results, indent=2, sort_keys=True) + "\n").encode()


def build(
    path: str | Path,
    out_dir: str | Path,
    *,
    options: BuildOptions | None = None,
    emit: Sequence[str] = (),
    check_only: bool = False,
    progress: Callable[[str], None] | None = None,
    done: Callable[[str, float, str], None] | None = None,
    events: bool = True,
    contingencies: ContingencyMode | bool | None = None,
    jobs: int = 1,
    cache: Cache | None = None,
    source: Source | None = None,
    deliver: bool = True,
) -> BuildResult:
    """Build one mission into `out_dir/<mission>/` (or, with `check_only`, compare only):
    the stages, then a replan build per event of the mission file (`events`) and, with
    `contingencies` (a depth; True is the full replan), the table of drone losses the fleet
    can absorb, with each verified replan under `contingencies/`. `jobs` worker processes
    run the independent NLPs, the verifier's parts and the contingency rows; `cache` keeps
    the stages' results (`missionc.cache`). The manifest is written last, once, with the
    replans' and contingencies' sections and the sha256 of their files. `progress` hears
    each stage start, `done` each stage end (its name, wall time and what it made).
    `source` is the file already read (by a cluster's client); with `deliver` False nothing
    is written and the result carries the files, for `deliver_build`."""
    ctx = BuildContext(
        options or BuildOptions(),
        progress or (lambda _m: None),
        jobs=jobs,
        cache=cache,
        source_text=source.text if source is not None else None,
        source_inputs=dict(source.inputs) if source is not None else {},
    )
    if done is not None:
        ctx.done = done
    state = run(path, ctx)
    assert state.mission is not None
    files = dict(state.emission.files) if state.emission is not None else {}
    files.update(_ir_files(state, emit))
    replans: list[str] = []
    warnings: list[Diagnostic] = []
    later: dict[str, bytes] = {}  # files decided after the build: hashed into the manifest
    sections: dict[str, object] = {}
    if events and state.mission.events:
        extra, replans, warnings, sections["replans"] = _event_replans(state, ctx)
        later.update(extra)
    table_text = None
    if contingencies:
        table_text, extra, sections["contingencies"] = _contingencies(
            state, ctx, contingencies, jobs
        )
        later.update(extra)
    assert state.stored is not None
    later.update(state.stored.files)  # the copy of the inputs, hashed like every artefact
    sections["source"] = {"mission": state.stored.mission, "files": sorted(state.stored.files)}
    if state.emission is not None:
        files["manifest.json"] = state.emission.manifest(sections=sections, later=later)
    files.update(later)
    files.update(_review_views(files, ctx))
    files["build_results.json"] = _build_results(state.stored.mission, state.mission.name, ctx)
    result = BuildResult(
        state.mission.name,
        Path(out_dir) / state.mission.name,
        state.verdict,
        ctx.timings,
        (),
        tuple(replans),
        tuple(warnings),
        table_text,
        None,
        files,
    )
    return deliver_build(result, check_only) if deliver else result


def deliver_build(result: BuildResult, check_only: bool = False) -> BuildResult:
    """Write the files of an undelivered build into its folder (or, with `check_only`,
    compare them with it); the result without its files."""
    assert result.files is not None, "the build was delivered already"
    files, folder = dict(result.files), result.folder
    stale: tuple[str, ...] = ()
    changes = None
    if check_only:
        stale = tuple(_differences(folder, files))
        if stale:
            from missionc.review.api import change_summary

            changes = change_summary(folder, files)
    else:
        write_atomically(folder, files)
    return dataclasses.replace(result, stale=stale, changes=changes, files=None)


def _differences(folder: Path, files: dict[str, bytes]) -> list[str]:
    """`build --check`: the differences of `folder` from `files` (`output.differences`),
    the replans written into it later verified against their own manifests; MC505 when
    the folder cannot be read."""
    try:
        return differences(folder, files, lambda rel: _later_replan(folder, rel))
    except OSError as exc:
        raise os_problem(exc, folder, "read") from None


def _later_replan(parent: Path, rel: str) -> list[str]:
    """What is wrong with folder `rel` of the build in `parent`, a replan `missionc replan`
    wrote there after the build: its files against the hashes its own manifest records (its
    pictures and report drawn again from them), and the replan against its parent
    (`read_build`: the recorded event applied again, its state verified to the recorded
    verdict). Lines relative to `parent`."""
    from missionc.output.compare import REPLAN_ROOT
    from missionc.output.files import UnsafeFile
    from missionc.replan import replan_folder
    from missionc.replan.build_folder import read_build, read_manifest
    from missionc.review.views import review_files

    folder = parent / rel
    try:
        manifest = read_manifest(folder)
        if "replan" not in manifest:
            return [f"extra    {rel}/ (a build folder, but not a replan)"]
        files = _hashed_files(folder, manifest)
        expected: dict[str, bytes | str] = {**manifest["artefacts"]}
        if files is not None:  # intact: its views must be what they say
            expected.update(review_files(files, str(folder)))
            expected["manifest.json"] = files["manifest.json"]
        else:
            expected["manifest.json"] = _sha256(folder / "manifest.json")
        lines = differences(folder, expected, lambda sub: _later_replan(folder, sub))
        if not lines:
            event = read_build(folder).events[-1]
            if replan_folder(event) != posixpath.join(REPLAN_ROOT, posixpath.basename(rel)):
                return [f"invalid  {rel}/ (it holds the replan `{replan_folder(event)}`)"]
    except MissionError as exc:
        d = exc.diagnostics[0]
        return [f"invalid  {rel}/ ({d.code}: {d.message})"]
    except (OSError, UnsafeFile) as exc:  # changed while it was read
        return [f"invalid  {rel}/ ({exc})"]
    return [line[:9] + f"{rel}/" + line[9:] for line in lines]


def _sha256(path: Path) -> str:
    import hashlib

    from missionc.output.files import MAX_BUILD_FILE_BYTES, read_regular

    return hashlib.sha256(read_regular(path, MAX_BUILD_FILE_BYTES, follow=False)).hexdigest()


def _hashed_files(folder: Path, manifest: dict[str, Any]) -> dict[str, bytes] | None:
    """The manifest and the files it hashes, read from `folder`; None unless all intact."""
    import hashlib

    from missionc.output.files import MAX_BUILD_FILE_BYTES, UnsafeFile, read_inside

    out: dict[str, bytes] = {}
    try:
        for rel, sha in [("manifest.json", None), *manifest["artefacts"].items()]:
            data = read_inside(folder, rel, MAX_BUILD_FILE_BYTES)
            if sha is not None and hashlib.sha256(data).hexdigest() != sha:
                return None
            out[rel] = data
    except (UnsafeFile, OSError):
        return None
    return out


def replan(build_dir: str | Path, event_texts: Sequence[str]) -> list[tuple[Path, str]]:
    """Replan a finished build after each event: a verified build of its own written into
    `build_dir/replan/<event>/`, from the plan and trajectory saved in the build folder
    (`state/`). `build_dir` may itself be a replanned build (`.../replan/<event>/`): the
    events then chain (each at or after the last, MC602; the drones lost before take no new
    work). Returns (folder, summary) per event. The build folder is read as data (see
    `replan.build_folder`), under the lock of the build it descends from."""
    from missionc.replan.build_folder import root_build

    with mission_lock(root_build(Path(build_dir))):  # no build swaps the folder meanwhile
        return _replan_locked(Path(build_dir), event_texts)


def _replan_locked(build_dir: Path, event_texts: Sequence[str]) -> list[tuple[Path, str]]:
    from missionc.replan import parse_event, replan_files, replan_folder
    from missionc.replan.build_folder import check_next, read_build
    from missionc.review.views import review_files

    b = read_build(build_dir)
    chain = ""
    if b.events:
        chain = f"  after: {', '.join(e.name for e in b.events)}"
        chain += f" (lost: {', '.join(b.lost)})\n" if b.lost else "\n"
    out = []
    for text in event_texts:
        event = parse_event(text, b.mission)
        check_next(b, event)
        result, files = replan_files(
            b.mission,
            b.plan,
            b.trajectory,
            event,
            tool_version=__version__,
            unavailable=b.lost,
            closed=b.closed,
        )
        folder = build_dir / replan_folder(event)
        files.update(review_files(files, str(folder)))
        write_atomically(folder, files, locked=True)
        out.append((folder, result.summary() + chain))
    return out
