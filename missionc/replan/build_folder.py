"""Reading a build folder to replan it: what `missionc replan BUILD_DIR --event ...` and
`missionc build` (for the events of the mission file, and `--contingencies`) start from.

A build folder is data, never a pointer: everything is read from inside it, and nothing its
files name is opened outside it. `read_build(build_dir)` → BuildInputs (Mission, Plan,
Trajectory of a finished build): the manifest is read first (a regular file, strict JSON,
the shape of `schemas/manifest.schema.json`); the mission is loaded again from the copy of its
inputs the build put in `source/` (the paths and SHA-256 the manifest records; no symbolic
link followed, nothing outside `source/` read); the plan and trajectory are read back,
exactly, from `state/plan.json` and `state/trajectory.json` with the SHA-256 the manifest
records. MC606 when any of this does not hold: a hash missing or different, a file gone,
malformed, or of another mission. `build_results.json` is never read: it is the one file
that differs between identical builds, and nothing checks it.
`load_build(build_dir)` → (Mission, Plan, Trajectory).

A replanned build (`replan/<event>/`, or `contingencies/<event>/`, inside the build it
replans; its manifest has a `replan` section) is read too, so that events chain: its parent
is read first (recursively), the event its manifest records is applied to it again and the
mission is derived from it exactly as `replan` did (`replanned_mission`); the plan and
trajectory come from its own `state/`, checked against its manifest and against that
mission (every name a sortie uses exists in it, and verifying them gives the verdict the
manifest records). The drones lost in the chain (`BuildInputs.lost`) take no new work, and
`check_next(inputs, event)` (MC602) keeps the next event at or after the last one.
The stations the chain closed and its landing sites (`BuildInputs.closed`) stay closed to new
sorties. `root_build(folder)` is the build a chain of replans starts from.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jsonschema
import jsonschema.exceptions

from missionc.check.inputs import StoredInputs
from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.events import Event, names
from missionc.ir.events.record import MalformedRecord, event_from_record
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.output.files import MAX_BUILD_FILE_BYTES, UnsafeFile, read_inside
from missionc.replan.applied import Applied
from missionc.replan.handlers import handler_for
from missionc.replan.merge import replanned_mission
from missionc.resources import SCHEMA_DIR
from missionc.statefiles.read import plan_from_data, trajectory_from_data
from missionc.statefiles.write import STATE_PLAN, STATE_TRAJECTORY

CHAIN_FOLDERS = ("replan", "contingencies")
"""The folders of a build that hold its replanned builds (one per event)."""

ROBUSTNESS_TOLERANCE = 1e-6
"""m: how far the robustness of a replanned build, verified again, may be from the one its
manifest records (written with 6 decimals)."""


_AGAIN = "replan the parent build again (`missionc replan PARENT --event ...`)"
_BUILD = "build again (`missionc build MISSION -o DIR`) before replanning"


def _fail(message: str, hint: str) -> MissionError:
    return MissionError([Diagnostic("MC606", message, None, hint)])


@dataclass(frozen=True)
class BuildInputs:
    """What replanning starts from: the mission, plan and trajectory of a build folder."""

    mission: Mission
    plan: Plan
    trajectory: Trajectory
    events: tuple[Event, ...] = ()
    """For a replanned build, the events it was replanned after, the first first."""
    lost: tuple[str, ...] = ()
    """The drones lost in those events (sorted): they take no new work."""
    time: float | None = None
    """The time (s on the mission clock) of the last of those events; None for a build."""
    closed: tuple[str, ...] = ()
    """The stations those events closed, and their landing sites (sorted): no new sortie
    uses them, and a drone on the ground in one takes no more work."""


def _strict(name: str) -> object:
    raise ValueError(f"{name} is not a JSON number")


def read_json(folder: Path, rel: str, hint: str, sha256: str | None = None) -> Any:
    """The JSON document `rel` of the build in `folder` (a regular file inside it, strict
    JSON: no NaN or Infinity), checked against `sha256` when given; MC606 otherwise."""
    try:
        data = read_inside(folder, rel, MAX_BUILD_FILE_BYTES)
    except UnsafeFile as exc:
        raise _fail(f"`{folder / rel}` is not read: {exc.reason}", hint) from None
    except OSError as exc:
        raise _fail(f"`{folder / rel}` is gone or unreadable ({exc.strerror})", hint) from None
    if sha256 is not None and hashlib.sha256(data).hexdigest() != sha256:
        raise _fail(
            f"`{folder / rel}` changed since the build (its SHA-256 is not the manifest's)", hint
        )
    try:
        return json.loads(data, parse_constant=_strict)
    except ValueError as exc:
        raise _fail(f"`{folder / rel}` is not JSON ({exc})", hint) from None


def _read_state(folder: Path, rel: str, hashes: dict[str, Any], hint: str = _BUILD) -> object:
    if not isinstance(hashes.get(rel), str):
        raise _fail(f"the manifest of `{folder}` records no SHA-256 of {rel}", hint)
    return read_json(folder, rel, hint, hashes[rel])


@functools.cache
def _manifest_validator() -> jsonschema.protocols.Validator:
    schema = json.loads((SCHEMA_DIR / "manifest.schema.json").read_text(encoding="utf-8"))
    return jsonschema.Draft202012Validator(schema)


def read_manifest(folder: Path) -> dict[str, Any]:
    """The manifest of the build in `folder`, of the shape of its schema (MC606 otherwise)."""
    manifest = read_json(
        folder, "manifest.json", "give the folder `missionc build` wrote, e.g. build/paper_mockup"
    )
    error = jsonschema.exceptions.best_match(_manifest_validator().iter_errors(manifest))
    if error is not None:
        at = "/".join(str(p) for p in error.absolute_path) or "the top level"
        raise _fail(
            f"`{folder / 'manifest.json'}` is not a missionc manifest (malformed at {at})",
            "give the folder `missionc build` wrote, e.g. build/paper_mockup",
        )
    assert isinstance(manifest, dict)
    return manifest


def _source_mission(folder: Path, manifest: dict[str, Any]) -> Mission:
    """The mission loaded again from the copy of its inputs in `folder`'s source/,
    the one the build was made from."""
    from missionc.check.mission_file import load_inputs

    source = manifest.get("source")
    if not isinstance(source, dict):
        raise _fail(
            f"the manifest of `{folder}` records no copy of the mission file (a build by a "
            "missionc from before source/ existed)",
            _BUILD,
        )
    mission = load_inputs(StoredInputs(folder, source["mission"], manifest["artefacts"]))
    if mission.source_sha256 != manifest["mission"]["source_sha256"]:
        raise _fail(
            f"`{folder / source['mission']}` is not the mission file the manifest records",
            _BUILD,
        )
    inputs = manifest.get("mission", {}).get("inputs")
    if inputs is not None and inputs != [
        {"path": i.path, "sha256": i.sha256} for i in mission.inputs
    ]:
        raise _fail(
            f"a file the mission file `{source['mission']}` names (a tower CSV) is not the one "
            "the manifest records",
            "build again before replanning",
        )
    return mission


def read_build(build_dir: str | Path) -> BuildInputs:
    """The mission, plan and trajectory of the build in `build_dir` (see the module doc)."""
    folder = Path(build_dir)
    manifest = read_manifest(folder)
    if "replan" in manifest:
        return _read_replanned(folder, manifest)
    mission = _source_mission(folder, manifest)
    hashes = manifest["artefacts"]
    plan = plan_from_data(
        _read_state(folder, STATE_PLAN, hashes), mission, where=str(folder / STATE_PLAN)
    )
    trajectory = trajectory_from_data(
        _read_state(folder, STATE_TRAJECTORY, hashes),
        mission,
        plan,
        where=str(folder / STATE_TRAJECTORY),
    )
    return BuildInputs(mission, plan, trajectory)


def root_build(folder: Path) -> Path:
    """The build a replanned build in `folder` descends from (`folder` itself for a build):
    up through `…/replan/<event>` and `…/contingencies/<row>` while a build is there."""
    while (
        folder.parent.name in CHAIN_FOLDERS and (folder.parent.parent / "manifest.json").is_file()
    ):
        folder = folder.parent.parent
    return folder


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
    linked = folder.is_symlink() or folder.parent.is_symlink()  # the chain stays in the build
    if (
        linked
        or folder.parent.name not in CHAIN_FOLDERS
        or not (parent / "manifest.json").is_file()
    ):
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
    hashes = manifest["artefacts"]
    plan = plan_from_data(
        _read_state(folder, STATE_PLAN, hashes, _AGAIN),
        applied.mission,
        where=str(folder / STATE_PLAN),
    )
    mission = replanned_mission(applied, plan)
    trajectory = trajectory_from_data(
        _read_state(folder, STATE_TRAJECTORY, hashes, _AGAIN),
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
