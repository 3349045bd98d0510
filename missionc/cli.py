"""Command line: thin click commands over `missionc.api`.

Exit codes: 0 ok, 1 invalid or unsatisfiable mission (diagnostics printed), 2 usage or
internal error. A user error never prints a traceback.
"""

from __future__ import annotations

import importlib.util
import json
import os
import sys
import traceback
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

import click

from missionc import __version__, api
from missionc.diagnostics import (
    Diagnostic,
    MissionError,
    explain,
    known_codes,
    render_github,
    render_human,
    render_json,
)
from missionc.ir.mission import Formulation
from missionc.pipeline import BuildOptions
from missionc.review.commands import diff_cmd, dump_cmd

F = TypeVar("F", bound=Callable[..., Any])

FORMAT = click.option(
    "--format",
    "fmt",
    type=click.Choice(["human", "json", "github"]),
    default="human",
    show_default=True,
    help="How diagnostics and results are printed (json: results on stdout, diagnostics on "
    "stderr).",
)


def assign_options(fn: F) -> F:
    """--time-limit and --gap: the assignment MILP's stopping rules."""
    fn = click.option(
        "--gap",
        type=click.FloatRange(min=0),
        default=None,
        help="Assignment MILP relative gap (overrides the mission file).",
    )(fn)
    return click.option(
        "--time-limit",
        type=click.FloatRange(min=0, min_open=True),
        default=None,
        help="Assignment MILP time limit in seconds (overrides the mission file).",
    )(fn)


def _print_diagnostics(
    diags: Sequence[Diagnostic], fmt: str, texts: Mapping[str, str] | None = None
) -> None:
    """Render `diags`, quoting lines of `texts` only (file → text: what the loader parsed,
    or a command-line event); no file is opened to quote it."""
    if not diags:
        return
    if fmt == "json":
        click.echo(render_json(diags), err=True)
    elif fmt == "github":
        click.echo(render_github(diags))
    else:
        click.echo(render_human(diags, texts or {}), err=True)


def _run(fmt: str, fn: Callable[[], int], texts: Mapping[str, str] | None = None) -> None:
    """Run a command body, mapping MissionError to exit 1 and anything else to exit 2."""
    try:
        code = fn()
    except MissionError as exc:
        _print_diagnostics(exc.diagnostics, fmt, {**exc.sources, **(texts or {})})
        n = sum(1 for d in exc.diagnostics if d.severity.value == "error")
        if fmt == "human":
            click.echo(f"{n} error(s)", err=True)
        sys.exit(1)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(2)
    except Exception:  # an internal error is a bug: say so, with the trace for the report
        click.echo(
            "missionc: internal error (this is a bug in missionc, please report it):", err=True
        )
        click.echo(traceback.format_exc(), err=True)
        sys.exit(2)
    sys.exit(code)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="missionc")
def main() -> None:
    """missionc: compile drone missions for bird diverter installation."""


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option(
    "--emit-ir",
    "emit_ir",
    default="",
    metavar="LIST",
    help="Print intermediate forms as canonical JSON: mission, stl.",
)
@FORMAT
def check(files: tuple[str, ...], emit_ir: str, fmt: str) -> None:
    """Check mission FILES and print a summary of each."""
    wanted = api.parse_emit_ir(emit_ir, allowed=("mission", "stl"))

    def body() -> int:
        errors: list[Diagnostic] = []
        sources: dict[str, str] = {}
        for f in files:
            try:
                result = api.check(f)
            except MissionError as exc:
                errors.extend(exc.diagnostics)
                sources.update(exc.sources)
                continue
            _print_diagnostics(result.warnings, fmt)
            if not wanted and fmt == "json":
                click.echo(json.dumps(api.check_json(result), indent=2, sort_keys=True))
            elif not wanted:
                click.echo(result.summary)
            for kind in wanted:
                sys.stdout.write(api.emit_ir(result.mission, kind))
        if errors:
            raise MissionError(errors, sources)
        return 0

    _run(fmt, body)


def _progress_printer(name: str) -> tuple[Callable[[str], None], Callable[[str, float, str], None]]:
    """Stage progress on stderr: on a terminal, each stage as it starts; always, one line per
    stage when it ends, with its wall time and what it made (`assign 2.0 s, 7 sorties,
    optimal`), so a CI log shows where a build is and what each stage cost."""

    def done(stage: str, seconds: float, what: str) -> None:
        click.echo(f"  {name}: {stage} {seconds:.1f} s" + (f", {what}" if what else ""), err=True)

    if os.environ.get("CI") or not sys.stderr.isatty():
        return (lambda _stage: None), done
    return (lambda stage: click.echo(f"  {name}: {stage}...", err=True)), done


def _build_one(
    args: tuple[str, str, BuildOptions, tuple[str, ...], bool, bool, str | None, int, str | None],
) -> api.BuildResult:
    from missionc.cache import Cache
    from missionc.replan.contingency import ContingencyMode

    path, out, options, emit, check_only, show, contingencies, jobs, cache = args
    progress, done = _progress_printer(Path(path).stem) if show else (None, None)
    return api.build(
        path,
        out,
        options=options,
        emit=emit,
        check_only=check_only,
        progress=progress,
        done=done,
        contingencies=ContingencyMode(contingencies) if contingencies else None,
        jobs=jobs,
        cache=Cache(cache) if cache else None,
    )


def _on_cluster(
    files: Sequence[str],
    out: str,
    options: BuildOptions,
    emit: tuple[str, ...],
    check_only: bool,
    contingencies: str | None,
    cache: str | None,
    scheduler: str | None,
    jobs: int,
) -> tuple[list[api.BuildResult], list[Diagnostic], dict[str, str]]:
    """Build `files` on a Dask cluster (`missionc.cluster`): the results, the diagnostics
    and the texts they may quote."""
    from missionc import cluster

    results: list[api.BuildResult] = []
    errors: list[Diagnostic] = []
    sources: dict[str, str] = {}
    tasks = []
    for f in files:
        try:
            source = api.read_mission_source(f)
        except MissionError as exc:
            errors.extend(exc.diagnostics)
            sources.update(exc.sources)
            continue
        tasks.append(cluster.MissionTask(source, out, options, emit, contingencies, cache))

    def report(mission: str, line: str) -> None:
        click.echo(f"  {mission}: {line}", err=True)

    for r in cluster.build_many(
        tasks, scheduler=scheduler, workers=jobs, check_only=check_only, progress=report
    ):
        if isinstance(r, cluster.Failed):
            errors.extend(r.diagnostics)
            sources.update(r.sources)
        else:
            results.append(r)
    return results, errors, sources


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--out",
    "out",
    default="build",
    show_default=True,
    type=click.Path(file_okay=False),
    help="Output folder; each mission gets DIR/<name>/.",
)
@click.option(
    "--check",
    "check_only",
    is_flag=True,
    help="Rebuild in memory; exit 1 if the files on disk differ.",
)
@click.option(
    "--jobs",
    "-j",
    default=1,
    show_default=True,
    type=click.IntRange(1, 64),
    help="Worker processes. Several missions: built side by side on a local Dask cluster of "
    "N workers. One mission: its independent NLPs, verifier parts and contingency replans.",
)
@click.option(
    "--cache",
    "cache_dir",
    default=None,
    type=click.Path(file_okay=False),
    help="Build cache folder (default DIR/.missionc-cache): stages whose inputs did not "
    "change are not computed again. Verification always runs.",
)
@click.option("--no-cache", is_flag=True, help="Build everything afresh; read and write no cache.")
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="Build the missions on the Dask cluster at ADDRESS (e.g. tcp://10.0.0.5:8786).",
)
@click.option(
    "--emit-ir",
    "emit_ir",
    default="",
    metavar="LIST",
    help="Also write intermediate forms into DIR/<name>/ir/: mission, stl, plan, trajectory.",
)
@assign_options
@click.option(
    "--contingencies",
    is_flag=True,
    help="Also replan the loss of every drone at every sortie boundary (verified replans under "
    "DIR/<name>/contingencies/), tabulated in the terminal and the manifest.",
)
@click.option(
    "--contingency-depth",
    "depth",
    type=click.Choice(["replan", "assign"]),
    default="replan",
    show_default=True,
    help="With --contingencies: full replans, or the reassignment only (quick, no files).",
)
@click.option(
    "--formulation",
    type=click.Choice([f.value for f in Formulation]),
    default=None,
    help="Trajectory objective (overrides the mission file).",
)
@FORMAT
def build(
    files: tuple[str, ...],
    out: str,
    check_only: bool,
    jobs: int,
    emit_ir: str,
    time_limit: float | None,
    gap: float | None,
    formulation: str | None,
    contingencies: bool,
    depth: str,
    cache_dir: str | None,
    no_cache: bool,
    scheduler: str | None,
    fmt: str,
) -> None:
    """Build mission FILES into verified autopilot missions, an MCAP log and a manifest."""
    from missionc.cache import DEFAULT_FOLDER

    emit = api.parse_emit_ir(emit_ir, allowed=api.IR_KINDS)
    options = BuildOptions(time_limit, gap, Formulation(formulation) if formulation else None)
    if no_cache and cache_dir:
        raise click.UsageError("--cache and --no-cache exclude each other")
    cache = None if no_cache else str(Path(cache_dir or Path(out) / DEFAULT_FOLDER).resolve())
    depth_or_none = depth if contingencies else None
    on_cluster = bool(scheduler) or (jobs > 1 and len(files) > 1)
    if on_cluster and importlib.util.find_spec("distributed") is None:
        raise click.UsageError(
            "building several missions side by side (--jobs > 1) or on a cluster "
            "(--scheduler) needs Dask: pip install 'missionc[cluster]'"
        )

    def body() -> int:
        # one mission: its NLPs, verifier parts and contingency replans use the jobs;
        # several: the missions do, on a Dask cluster
        inner = jobs if len(files) == 1 else 1
        jobs_args = [
            (f, out, options, emit, check_only, True, depth_or_none, inner, cache) for f in files
        ]
        results: list[api.BuildResult] = []
        errors: list[Diagnostic] = []
        sources: dict[str, str] = {}
        if on_cluster:
            outcomes, errors, sources = _on_cluster(
                files, out, options, emit, check_only, depth_or_none, cache, scheduler, jobs
            )
        else:
            outcomes = []
            for a in jobs_args:
                try:
                    outcomes.append(_build_one(a))
                except MissionError as exc:
                    errors.extend(exc.diagnostics)
                    sources.update(exc.sources)
        results.extend(outcomes)
        if fmt == "json":
            stale = any(r.stale for r in results)
            click.echo(json.dumps([api.result_json(r) for r in results], indent=2, sort_keys=True))
            _print_diagnostics([w for r in results for w in r.warnings], fmt)
            if errors:
                raise MissionError(errors)
            return 1 if stale and check_only else 0
        stale = False
        for r in results:
            v = r.verdict
            verdict = (
                f"verified, robustness {v.robustness:.3f} m >= epsilon {v.epsilon:g} m"
                if v is not None and v.satisfied
                else "NOT verified"
            )
            total = sum(r.timings.values())
            if check_only:
                if r.stale:
                    stale = True
                    click.echo(f"{r.mission}: artefacts in {r.folder} are stale:")
                    for line in r.stale:
                        click.echo(f"  {line}")
                    if r.changes:
                        click.echo(f"{r.mission}: what changed")
                        click.echo("\n".join(f"  {line}" for line in r.changes.splitlines()))
                else:
                    click.echo(f"{r.mission}: artefacts in {r.folder} are up to date")
            else:
                click.echo(f"{r.mission}: {verdict}; artefacts in {r.folder}/ ({total:.1f} s)")
            _print_diagnostics(r.warnings, fmt)
            for text in r.replans:
                click.echo("\n".join(f"  {line}" for line in text.splitlines()))
            if r.contingencies:
                click.echo(f"{r.mission}: contingencies (drone lost at a sortie boundary)")
                click.echo(r.contingencies)
        if errors:
            raise MissionError(errors, sources)
        return 1 if stale else 0

    _run(fmt, body)


@main.command()
@click.argument("file", type=click.Path(dir_okay=False))
@assign_options
@FORMAT
def plan(file: str, time_limit: float | None, gap: float | None, fmt: str) -> None:
    """Run the assignment stage only and print the Plan IR as canonical JSON."""

    def body() -> int:
        sys.stdout.write(api.plan_json(file, BuildOptions(time_limit, gap)))
        return 0

    _run(fmt, body)


@main.command()
@click.argument("build_dir", type=click.Path(file_okay=False, exists=True))
@click.option(
    "--event",
    "events",
    multiple=True,
    required=True,
    metavar="TEXT",
    help='The event, e.g. "d1 fails at 48", "d1 fails at 65 land_here", '
    '"install_failure s01_sw_03", "drone_delay d2 30 10". Repeatable.',
)
@FORMAT
def replan(build_dir: str, events: tuple[str, ...], fmt: str) -> None:
    """Replan the build in BUILD_DIR (e.g. build/paper_mockup) after each EVENT."""

    def body() -> int:
        done = api.replan(build_dir, events)
        if fmt == "json":
            rows = [{"folder": str(folder), "summary": summary} for folder, summary in done]
            click.echo(json.dumps(rows, indent=2, sort_keys=True))
            return 0
        for folder, summary in done:
            click.echo(f"{summary}\n  artefacts in {folder}/")
        return 0

    # one event: its diagnostics quote it (`--event:1:COL`, the text and a caret)
    _run(fmt, body, {"--event": events[0]} if len(events) == 1 else None)


@main.group()
def generate() -> None:
    """Write generated mission files (scenarios for fleet sizing and benchmarks)."""


@generate.command(name="line")
@click.option("--spans", type=click.IntRange(1, 1000), required=True, help="Spans of the line.")
@click.option("--drones", type=click.IntRange(1, 500), required=True, help="Drones of the fleet.")
@click.option(
    "--capacity",
    type=click.IntRange(1, 100),
    default=5,
    show_default=True,
    help="Diverters a drone carries per sortie.",
)
@click.option(
    "--stations",
    type=click.IntRange(0, 500),
    default=0,
    show_default=True,
    help="Refilling stations, alternately on each side (0: one per 2.5 spans).",
)
@click.option(
    "--spacing",
    type=click.FloatRange(min=1.0),
    default=10.0,
    show_default=True,
    help="Metres between diverters.",
)
@click.option(
    "--seed",
    type=int,
    default=0,
    show_default=True,
    help="Seed of the span lengths, tower heights and bends.",
)
@click.option(
    "--span-length",
    type=click.FloatRange(min=40.0),
    default=300.0,
    show_default=True,
    help="Mean span length (m).",
)
@click.option(
    "--bend",
    type=click.FloatRange(0.0, 59.0),
    default=5.0,
    show_default=True,
    help="Largest turn of the line at a tower (degrees; 0: straight).",
)
@click.option(
    "--tower-height",
    type=click.FloatRange(min=10.0),
    default=40.0,
    show_default=True,
    help="Mean tower height (m); each varies by up to 5 m.",
)
@click.option(
    "--wires", type=click.IntRange(1, 2), default=1, show_default=True, help="Shield wires."
)
@click.option(
    "--horizon",
    "horizon_min",
    type=click.IntRange(1, 24 * 60),
    default=None,
    help="Horizon in minutes (default: 1.5 times an estimate of the makespan).",
)
@click.option("--name", default=None, help="Mission name (default line_<N>span_<K>d_s<seed>).")
@click.option(
    "-o",
    "--out",
    "out",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write the mission file here (default: standard output).",
)
def generate_line(
    spans: int,
    drones: int,
    capacity: int,
    stations: int,
    spacing: float,
    seed: int,
    span_length: float,
    bend: float,
    tower_height: float,
    wires: int,
    horizon_min: int | None,
    name: str | None,
    out: str | None,
) -> None:
    """A power line of SPANS spans with a fleet of DRONES drones, as a mission file."""
    from missionc.generate import LineScenario, line_mission

    scenario = LineScenario(
        spans=spans,
        drones=drones,
        capacity=capacity,
        stations=stations,
        spacing=spacing,
        seed=seed,
        span_length=span_length,
        bend=bend,
        tower_height=tower_height,
        wires=wires,
        horizon_min=horizon_min,
        name=name,
    )

    def body() -> int:
        generated = line_mission(scenario)
        if out is None:
            sys.stdout.write(generated.text)
        else:
            Path(out).write_text(generated.text, encoding="utf-8")
            click.echo(
                f"{out}: {generated.name}, {generated.targets} diverters over "
                f"{generated.length / 1000:.2f} km, horizon {generated.horizon_min} min",
                err=True,
            )
        return 0

    _run("human", body)


@main.command(name="explain")
@click.argument("code", required=False)
def explain_cmd(code: str | None) -> None:
    """Print what diagnostic CODE (e.g. MC204) means and how to fix it, or what an event
    kind (e.g. drone_failure) does."""
    from missionc.ir.events import BY_NAME, explain_page

    if code is None:
        pages = [(c, explain(c)) for c in known_codes()]
        pages += [(k, explain_page(k)) for k in BY_NAME]
        for c, page in pages:
            click.echo(page.splitlines()[0].lstrip("# ") if page else c)
        return
    text = explain(code) or explain_page(code)
    if text is None:
        click.echo(
            f"unknown diagnostic code or event kind {code!r}; `missionc explain` lists them",
            err=True,
        )
        sys.exit(2)
    click.echo(text.rstrip())


main.add_command(diff_cmd)
main.add_command(dump_cmd)


if __name__ == "__main__":
    main()
