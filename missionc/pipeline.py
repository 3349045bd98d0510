"""The build pipeline: the ordered stages, listed once in `STAGES`, and the BuildContext.

Each stage is a function `(BuildState, BuildContext) -> BuildState` that reads the IR of the
stages before it and adds its own (frozen dataclasses; nothing is changed in place):

    load     mission file          → Mission IR
    lower    Mission IR            → STL spec (the paper's φ plus user requirements)
    assign   Mission IR            → Plan IR (MILP on HiGHS)
    optimise Mission IR, Plan IR   → Trajectory IR (NLP on IPOPT)
    verify   all of the above      → Verdict (exact robustness, limits, between samples)
    emit     all of the above      → Emission (artefact bytes by relative path, and the
                                     sortie records the manifest is assembled from)

Solver modules are imported inside their stage so that `missionc check` starts fast.

With a cache (`BuildContext.cache`), the assign and optimise stages store their result under
the sha256 of the code version and of what they read: the mission as the stages read it
(`stage_mission`: no spans, events, description, source names or `timing.start`; a tower
CSV's towers are in it) and, for optimise, the plan; the optimise stage also caches each NLP
(`missionc.trajectory.parallel`). The verify and emit stages are never cached: every build
checks the trajectory it emits and writes its files afresh (the wall clock, the manifest's
input files). `BuildContext.jobs` > 1 runs the
independent NLPs and the verifier's clauses in that many worker processes, with the same
result as one.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from missionc import __version__
from missionc.cache import Cache, memo
from missionc.ir.mission import Formulation, Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import Spec
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import Verdict
from missionc.workers import SERIAL, Workers

if TYPE_CHECKING:
    from missionc.check.inputs import StoredSource
    from missionc.emit import Emission


@dataclass(frozen=True)
class BuildOptions:
    """Command-line overrides of the mission file's solver options."""

    assign_time_limit: float | None = None
    assign_gap: float | None = None
    formulation: Formulation | None = None
    stop_after: str | None = None


@dataclass
class BuildContext:
    """Options, the progress callbacks (`progress` when a stage starts; `done` when it ends,
    with its wall time and what it made, e.g. `7 sorties, optimal`), the wall time of each
    stage (build_results.json); the worker processes (`jobs`), the build cache (None: no
    cache) and the mission file's text and the files it names when they were read elsewhere
    (by the client of a cluster: `source_text`, `source_inputs`)."""

    options: BuildOptions = BuildOptions()
    progress: Callable[[str], None] = lambda _msg: None
    timings: dict[str, float] = field(default_factory=dict)
    done: Callable[[str, float, str], None] = lambda _stage, _seconds, _what: None
    jobs: int = 1
    cache: Cache | None = None
    workers: Workers = SERIAL
    source_text: str | None = None
    source_inputs: dict[str, bytes] = field(default_factory=dict)


@dataclass(frozen=True)
class BuildState:
    source: Path
    stored: StoredSource | None = None
    """The copy of the files the mission was loaded from, for the build folder's source/."""
    mission: Mission | None = None
    spec: Spec | None = None
    plan: Plan | None = None
    trajectory: Trajectory | None = None
    verdict: Verdict | None = None
    emission: Emission | None = None


def _need(value: Any, what: str) -> Any:
    if value is None:
        raise RuntimeError(f"pipeline stage needs {what}, which an earlier stage did not produce")
    return value


def stage_load(s: BuildState, ctx: BuildContext) -> BuildState:
    from missionc.check.mission_file import load_mission_files

    supplied = None if ctx.source_text is None else ctx.source_inputs
    loaded = load_mission_files(s.source, supplied)
    mission = loaded.mission
    o = ctx.options
    if o.assign_time_limit is not None or o.assign_gap is not None or o.formulation is not None:
        solver = dataclasses.replace(
            mission.solver,
            assign_time_limit=o.assign_time_limit
            if o.assign_time_limit is not None
            else mission.solver.assign_time_limit,
            assign_gap=o.assign_gap if o.assign_gap is not None else mission.solver.assign_gap,
            formulation=o.formulation or mission.solver.formulation,
        )
        mission = dataclasses.replace(mission, solver=solver)
    return dataclasses.replace(s, mission=mission, stored=loaded.stored)


def stage_lower(s: BuildState, ctx: BuildContext) -> BuildState:
    from missionc.stl.lower import lower

    return dataclasses.replace(s, spec=lower(_need(s.mission, "the mission")))


def stage_mission(mission: Mission) -> Mission:
    """The mission as the assign and optimise stages read it (and their cache keys): without
    its events (the replans'), description, source file name and sha256 and the files it
    was read from (the manifest's; a tower CSV's towers are in the mission itself), and
    without `timing.start` (the wall clock of t = 0, which only the emitted files read)."""
    return dataclasses.replace(
        mission,
        events=(),
        description="",
        source_file="",
        source_sha256="",
        inputs=(),
        timing=dataclasses.replace(mission.timing, start=None),
    )


def stage_assign(s: BuildState, ctx: BuildContext) -> BuildState:
    from missionc.assign import assign
    from missionc.statefiles.read import plan_from_data
    from missionc.statefiles.write import plan_state

    mission = stage_mission(_need(s.mission, "the mission"))
    plan = memo(
        ctx.cache,
        "assign",
        (mission,),
        lambda: assign(mission),
        plan_state,
        lambda payload: plan_from_data(json.loads(payload), mission),
    )
    return dataclasses.replace(s, plan=plan)


def stage_optimise(s: BuildState, ctx: BuildContext) -> BuildState:
    from missionc.statefiles.read import trajectory_from_data
    from missionc.statefiles.write import trajectory_state
    from missionc.trajectory import GroupRunner, optimise

    mission, plan = stage_mission(_need(s.mission, "the mission")), _need(s.plan, "the plan")
    runner = GroupRunner(ctx.workers, ctx.cache)
    traj = memo(
        ctx.cache,
        "optimise",
        (mission, plan),
        lambda: optimise(mission, plan, runner=runner),
        trajectory_state,
        lambda payload: trajectory_from_data(json.loads(payload), mission, plan),
    )
    return dataclasses.replace(s, trajectory=traj)


def stage_verify(s: BuildState, ctx: BuildContext) -> BuildState:
    from missionc.verify import require_verified

    mission, plan = _need(s.mission, "the mission"), _need(s.plan, "the plan")
    trajectory, spec = _need(s.trajectory, "the trajectory"), _need(s.spec, "the spec")
    verdict = require_verified(mission, plan, trajectory, spec, ctx.workers)
    return dataclasses.replace(s, verdict=verdict)


def stage_emit(s: BuildState, ctx: BuildContext) -> BuildState:
    from missionc.emit import emit

    emission = emit(
        _need(s.mission, "the mission"),
        _need(s.plan, "the plan"),
        _need(s.trajectory, "the trajectory"),
        _need(s.verdict, "the verdict"),
        tool_version=__version__,
        spec=_need(s.spec, "the spec"),
    )
    return dataclasses.replace(s, emission=emission)


StageFn = Callable[[BuildState, BuildContext], BuildState]

STAGES: tuple[tuple[str, StageFn], ...] = (
    ("load", stage_load),
    ("lower", stage_lower),
    ("assign", stage_assign),
    ("optimise", stage_optimise),
    ("verify", stage_verify),
    ("emit", stage_emit),
)
STAGE_NAMES = tuple(name for name, _ in STAGES)


def stage_summary(name: str, s: BuildState) -> str:
    """What a stage made, in a few words (`7 sorties, optimal`)."""
    if name == "load" and s.mission is not None:
        return f"{len(s.mission.targets)} targets, {len(s.mission.drones)} drones"
    if name == "lower" and s.spec is not None:
        return f"{len(s.spec.clauses)} clauses"
    if name == "assign" and s.plan is not None:
        n = sum(len(dp.sorties) for dp in s.plan.drones)
        gap = f", gap {s.plan.gap:.2%}" if s.plan.gap and s.plan.gap > 0 else ""
        return f"{n} sorties, {s.plan.status.value}{gap}"
    if name == "optimise" and s.trajectory is not None:
        ok = sum(1 for r in s.trajectory.reports if r.success)
        return f"{len(s.trajectory.reports)} solves ({ok} converged)"
    if name == "verify" and s.verdict is not None:
        v = s.verdict
        return f"verified, robustness {v.robustness:.3f} m" if v.satisfied else "NOT verified"
    if name == "emit" and s.emission is not None:
        return f"{len(s.emission.files) + 1} files"
    return ""


def run(source: str | Path, ctx: BuildContext) -> BuildState:
    """Run the stages in order (up to `ctx.options.stop_after`); MissionError stops the run.
    The worker processes of `ctx.jobs` are started when first needed and closed at the end."""
    state = BuildState(Path(source))
    with Workers(ctx.jobs) as workers:
        ctx.workers = workers
        try:
            for name, fn in STAGES:
                ctx.progress(name)
                start = time.perf_counter()
                state = fn(state, ctx)
                ctx.timings[name] = time.perf_counter() - start
                ctx.done(name, ctx.timings[name], stage_summary(name, state))
                if ctx.options.stop_after == name:
                    break
        finally:
            ctx.workers = SERIAL
    return state
