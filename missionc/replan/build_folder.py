"""Reading a build folder to replan it: what `missionc replan BUILD_DIR --event ...` and
`missionc build` (for the events of the mission file, and `--contingencies`) start from.

`read_build(build_dir)` → BuildInputs (Mission, Plan, Trajectory of a finished build, and
where the plan came from): the mission is loaded again from the source recorded in
`build_results.json` (MC606 when that file is gone or its SHA-256 differs from the
manifest's); the plan and trajectory are read back, exactly, from `state/plan.json` and
`state/trajectory.json` (MC606 when a file is gone, its SHA-256 differs from the one the
manifest records, or it is malformed or of another mission). A folder built before the
state files existed (its manifest records none) falls back to computing the plan and
trajectory again with the deterministic assign and optimise stages, and says so in `note`.
`load_build(build_dir)` → (Mission, Plan, Trajectory), the same without the note.

A replanned build (`replan/<event>/`, or `contingencies/<event>/`, inside the build it
replans; its manifest has a `replan` section) is read too, so that events chain: its parent
is read first (recursively), the event its manifest records is applied to it again and the
mission is derived from it exactly as `replan` did (`replanned_mission`); the plan and
trajectory come from its own `state/`, checked against its manifest and against that
mission (every name a sortie uses exists in it, and verifying them gives the verdict the
manifest records). The drones lost in the chain (`BuildInputs.lost`) take no new work, and
`check_next(inputs, event)` (MC602) keeps the next event at or after the last one.
The stations the chain closed and its landing sites (`BuildInputs.closed`) stay closed to new
sorties. MC606 when any of this does not hold.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.events import Event, names
from missionc.ir.events.record import MalformedRecord, event_from_record
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.replan.applied import Applied
from missionc.replan.handlers import handler_for
from missionc.replan.merge import replanned_mission
from missionc.statefiles.read import plan_from_data, trajectory_from_data
from missionc.statefiles.write import STATE_PLAN, STATE_TRAJECTORY

CHAIN_FOLDERS = ("replan", "contingencies")
"""The folders of a build that hold its replanned builds (one per event)."""

ROBUSTNESS_TOLERANCE = 1e-6
"""m: how far the robustness of a replanned build, verified again, may be from the one its
manifest records (written with 6 decimals)."""


_AGAIN = "replan the parent build again (`missionc replan PARENT --event ...`)"


def _fail(message: str, hint: str) -> MissionError:
    return MissionError([Diagnostic("MC606", message, None, hint)])


@dataclass(frozen=True)
class BuildInputs:
    """What replanning starts from. `from_state`: the plan and trajectory were read from the
    build folder; otherwise they were computed again, and `note` says so."""

    mission: Mission
    plan: Plan
    trajectory: Trajectory
    from_state: bool
    note: str | None = None
    events: tuple[Event, ...] = ()
    """For a replanned build, the events it was replanned after, the first first."""
    lost: tuple[str, ...] = ()
    """The drones lost in those events (sorted): they take no new work."""
    time: float | None = None
    """The time (s on the mission clock) of the last of those events; None for a build."""
    closed: tuple[str, ...] = ()
    """The stations those events closed, and their landing sites (sorted): no new sortie
    uses them, and a drone on the ground in one takes no more work."""


def _read_state(
    folder: Path, rel: str, sha256: str, hint: str = "build again before replanning"
) -> object:
    try:
        data = (folder / rel).read_bytes()
    except OSError as exc:
        raise _fail(
            f"`{folder / rel}`, which the manifest records, is gone ({exc.strerror})", hint
        ) from exc
    if hashlib.sha256(data).hexdigest() != sha256:
        raise _fail(
            f"`{folder / rel}` changed since the build (its SHA-256 is not the manifest's)", hint
        )
    try:
        return json.loads(data)
    except ValueError as exc:
        raise _fail(f"`{folder / rel}` is not JSON ({exc})", hint) from exc


def _read_manifest(folder: Path) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """The manifest of the build in `folder` and its `build_results.json` (None for a
    replanned build, whose manifest has a `replan` section)."""
    try:
        manifest = json.loads((folder / "manifest.json").read_text())
        replanned = isinstance(manifest, dict) and "replan" in manifest
        results = None if replanned else json.loads((folder / "build_results.json").read_text())
    except (OSError, ValueError) as exc:
        raise _fail(
            f"`{folder}` is not a finished build folder ({exc})",
            "give the folder `missionc build` wrote, e.g. build/paper_mockup",
        ) from exc
    return manifest, results


def _source_mission(results: dict[str, Any], manifest: dict[str, Any]) -> Mission:
    """The mission loaded again from the source of the build, unchanged since."""
    from missionc.check.mission_file import load_mission

    source = Path(results["source"])
    if not source.is_file():
        raise _fail(
            f"the mission file `{source}` of the build is gone",
            "run replan from the folder the build was made in, or build again",
        )
    mission = load_mission(source)
    want = manifest.get("mission", {}).get("source_sha256")
    if want and want != mission.source_sha256:
        raise _fail(
            f"the mission file `{source}` changed since the build",
            "build again before replanning",
        )
    inputs = manifest.get("mission", {}).get("inputs")
    if inputs is not None and inputs != [
        {"path": i.path, "sha256": i.sha256} for i in mission.inputs
    ]:
        raise _fail(
            f"a file the mission file `{source}` names (a tower CSV) changed since the build",
            "build again before replanning",
        )
    return mission


def _computed_again(folder: Path, mission: Mission) -> BuildInputs:
    """The plan and trajectory of a build without state files, computed again."""
    from missionc.assign import assign
    from missionc.trajectory import optimise

    plan = assign(mission)
    note = (
        f"`{folder}` has no {STATE_PLAN} (built by an older missionc): its plan and "
        "trajectory were computed again from the mission file; build again to replan "
        "from the saved state"
    )
    return BuildInputs(mission, plan, optimise(mission, plan), False, note)


def read_build(build_dir: str | Path) -> BuildInputs:
    """The mission, plan and trajectory of the build in `build_dir` (see the module doc)."""
    folder = Path(build_dir)
    manifest, results = _read_manifest(folder)
    if results is None:
        return _read_replanned(folder, manifest)
    mission = _source_mission(results, manifest)
    hashes = manifest.get("artefacts", {})
    recorded = [rel for rel in (STATE_PLAN, STATE_TRAJECTORY) if rel in hashes]
    if not recorded:
        return _computed_again(folder, mission)
    if len(recorded) == 1:
        raise _fail(
            f"the manifest of `{folder}` records {recorded[0]} but not the other state file",
            "build again before replanning",
        )
    plan = plan_from_data(
        _read_state(folder, STATE_PLAN, hashes[STATE_PLAN]), mission, where=str(folder / STATE_PLAN)
    )
    trajectory = trajectory_from_data(
        _read_state(folder, STATE_TRAJECTORY, hashes[STATE_TRAJECTORY]),
        mission,
        plan,
        where=str(folder / STATE_TRAJECTORY),
    )
    return BuildInputs(mission, plan, trajectory, True)


def event_from_json(data: object, *, where: str = "the event") -> Event:
    """The Event written as `event_record(e)`, without its span (MC606 when `data` is not
    of that shape; `where` names it in the message)."""
    try:
        return event_from_record(data)
    except MalformedRecord as exc:
        raise _fail(f"{where} is malformed: {exc}", _AGAIN) from None


def _check_verdict(
    folder: Path, manifest: dict[str, Any], mission: Mission, plan: Plan, trajectory: Trajectory
) -> None:
    """MC606 unless verifying `plan` and `trajectory` against `mission` gives the verdict
    (satisfied, robustness) the manifest of `folder` records."""
    from missionc.verify import verify

    recorded = manifest.get("verification")
    want = recorded if isinstance(recorded, dict) else {}
    verdict = verify(mission, plan, trajectory)
    rho = verdict.robustness if math.isfinite(verdict.robustness) else None
    want_rho = want.get("robustness")
    if rho is None or want_rho is None:
        same_rho = rho is None and want_rho is None
    else:
        same_rho = isinstance(want_rho, int | float) and abs(rho - want_rho) <= ROBUSTNESS_TOLERANCE
    if want.get("satisfied") is not verdict.satisfied or not same_rho:

        def text(sat: object, r: object) -> str:
            state = "verified" if sat is True else "not verified"
            return f"{state}, robustness {r if r is None else f'{r:.6f} m'}"

        raise _fail(
            f"`{folder}` does not match the replan of its parent build it says it is: its "
            "plan and trajectory, verified against the mission derived from the parent and "
            f"the event, are {text(verdict.satisfied, rho)}; its manifest records "
            f"{text(want.get('satisfied'), want_rho)}",
            "replan the parent build again (`missionc replan PARENT --event ...`), with the "
            "missionc that wrote it",
        )


def _parent_of(folder: Path) -> Path:
    """The build a replanned build in `folder` replans (`<parent>/replan/<event>/`)."""
    parent = folder.parent.parent
    if folder.parent.name not in CHAIN_FOLDERS or not (parent / "manifest.json").is_file():
        raise _fail(
            f"`{folder}` is a replanned build, but not inside the build folder it replans "
            f"(`{parent}` is not a build)",
            "replan the folder where `missionc replan` or `missionc build` wrote it, "
            "e.g. build/paper_mockup/replan/d1_lost",
        )
    return parent


def _applied_again(
    base: BuildInputs, section: object, where: str, parent: Path
) -> tuple[Event, Applied]:
    """The event the manifest's `replan` section records, applied again to its parent."""
    from missionc.replan.handlers import apply_event

    event = event_from_json(
        section.get("event") if isinstance(section, dict) else None, where=where
    )
    try:
        applied = apply_event(base.mission, base.plan, base.trajectory, event)
    except MissionError as exc:
        first = exc.diagnostics[0]
        raise _fail(
            f"{where} cannot be applied again to its parent build `{parent}`: "
            f"{first.code} {first.message}",
            _AGAIN,
        ) from None
    recorded_time = section.get("time_s") if isinstance(section, dict) else None
    if recorded_time != applied.time:
        raise _fail(
            f"{where}, applied again to `{parent}`, happens at {applied.time:g} s, but the "
            f"manifest records {recorded_time} s",
            _AGAIN,
        )
    return event, applied


def _replanned_state(
    folder: Path, manifest: dict[str, Any], applied: Applied
) -> tuple[Mission, Plan, Trajectory]:
    """The mission derived from `applied` and the plan and trajectory of `folder`'s state,
    checked against it and against the verdict the manifest records."""
    hashes = manifest.get("artefacts", {})
    missing = [rel for rel in (STATE_PLAN, STATE_TRAJECTORY) if rel not in hashes]
    if missing:
        raise _fail(f"the manifest of `{folder}` records no {' or '.join(missing)}", _AGAIN)
    plan = plan_from_data(
        _read_state(folder, STATE_PLAN, hashes[STATE_PLAN], _AGAIN),
        applied.mission,
        where=str(folder / STATE_PLAN),
    )
    mission = replanned_mission(applied, plan)
    trajectory = trajectory_from_data(
        _read_state(folder, STATE_TRAJECTORY, hashes[STATE_TRAJECTORY], _AGAIN),
        mission,
        plan,
        where=str(folder / STATE_TRAJECTORY),
    )
    _check_verdict(folder, manifest, mission, plan, trajectory)
    return mission, plan, trajectory


def _read_replanned(folder: Path, manifest: dict[str, Any]) -> BuildInputs:
    """The inputs of the replanned build in `folder` (see the module doc)."""
    parent = _parent_of(folder)
    base = read_build(parent)
    where = f"the event in `{folder / 'manifest.json'}`"
    event, applied = _applied_again(base, manifest["replan"], where, parent)
    mission, plan, trajectory = _replanned_state(folder, manifest, applied)
    lost = set(base.lost) | ({applied.failed} if applied.failed else set())
    had = {s.name for s in base.mission.stations}
    sites = {s.name for s in mission.stations} - had  # a LAND_HERE landing site
    closed = set(base.closed) | set(applied.closed) | sites
    return BuildInputs(
        mission,
        plan,
        trajectory,
        base.from_state,
        base.note,
        (*base.events, event),
        tuple(sorted(lost)),
        applied.time,
        tuple(sorted(closed)),
    )


def check_next(inputs: BuildInputs, event: Event) -> None:
    """MC602 when `event` cannot follow the events the build in `inputs` was replanned
    after: it happens before the last of them, or names a drone lost in them."""
    if inputs.time is None:
        return
    last = inputs.events[-1]
    t = handler_for(event).when(event, inputs.plan)
    if t is not None and t < inputs.time:
        raise MissionError(
            [
                Diagnostic(
                    "MC602",
                    f"event `{event.name}` at {t:g} s is before event `{last.name}` at "
                    f"{inputs.time:g} s, after which this build was replanned",
                    event.span,
                    hint=f"events come in time order: give a time at or after {inputs.time:g} s, "
                    "or replan the build before that event instead",
                )
            ]
        )
    for drone in names(event, "drone"):
        if drone in inputs.lost:
            raise MissionError(
                [
                    Diagnostic(
                        "MC602",
                        f"event `{event.name}`: drone `{drone}` was lost in an earlier event "
                        f"({', '.join(e.name for e in inputs.events)}); it has no work left; "
                        "nothing to replan",
                        event.span,
                        hint="name a drone that is still flying",
                    )
                ]
            )


def load_build(build_dir: str | Path) -> tuple[Mission, Plan, Trajectory]:
    """The mission, plan and trajectory of the build in `build_dir` (see `read_build`)."""
    b = read_build(build_dir)
    return b.mission, b.plan, b.trajectory
