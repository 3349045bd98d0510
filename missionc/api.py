"""Library entry points behind the CLI: check(), build() → typed results.

Each function raises `MissionError` for invalid or unsatisfiable missions.
"""

from __future__ import annotations

import dataclasses
import json
import platform
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import click

from missionc import __version__
from missionc.diagnostics import Diagnostic
from missionc.ir.dump import dump_ir
from missionc.ir.mission import Mission
from missionc.ir.verdict import Verdict
from missionc.output import differences, write_atomically
from missionc.pipeline import BuildContext, BuildOptions, BuildState, run
from missionc.summary import summarise
from missionc.syntax.load import load_mission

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
        from missionc.stl.format import format_spec, spec_to_json
        from missionc.stl.lower import lower

        spec = lower(mission)
        from missionc.emit.canonical import canonical_json

        text = format_spec(spec)
        return (
            text
            + ("\n" if not text.endswith("\n") else "")
            + canonical_json(spec_to_json(spec), indent=2).decode("utf-8")
        )
    raise ValueError(f"IR `{kind}` needs a build")


@dataclass(frozen=True)
class BuildResult:
    mission: str
    folder: Path
    verdict: Verdict | None
    timings: dict[str, float]
    stale: tuple[str, ...] = ()


def _ir_files(state: BuildState, kinds: Sequence[str]) -> dict[str, bytes]:
    out: dict[str, bytes] = {}
    for kind in kinds:
        if kind == "mission" and state.mission is not None:
            out["ir/mission.json"] = dump_ir(state.mission)
        elif kind == "stl" and state.mission is not None:
            out["ir/stl.txt"] = emit_ir(state.mission, "stl").encode("utf-8")
        elif kind == "plan" and state.plan is not None:
            from missionc.assign import plan_to_json
            from missionc.emit.canonical import canonical_json

            out["ir/plan.json"] = canonical_json(plan_to_json(state.plan), indent=2)
        elif kind == "trajectory" and state.trajectory is not None:
            out["ir/trajectory.json"] = dump_ir(state.trajectory)
    return out


def plan_json(path: str | Path, options: BuildOptions) -> str:
    """Load and assign one mission; the Plan IR as canonical JSON text."""
    from missionc.assign import plan_to_json
    from missionc.emit.canonical import canonical_json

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


def build(
    path: str | Path,
    out_dir: str | Path,
    *,
    options: BuildOptions | None = None,
    emit: Sequence[str] = (),
    check_only: bool = False,
    progress: Callable[[str], None] | None = None,
) -> BuildResult:
    """Build one mission into `out_dir/<mission>/` (or, with `check_only`, compare only)."""
    ctx = BuildContext(options or BuildOptions(), progress or (lambda _m: None))
    state = run(path, ctx)
    assert state.mission is not None
    files = dict(state.artefacts or {})
    files.update(_ir_files(state, emit))
    results = {
        "mission": state.mission.name,
        "source": str(path),
        "timings_s": {k: round(v, 3) for k, v in ctx.timings.items()},
        "versions": _versions(),
        "host": {
            "node": platform.node(),
            "platform": platform.platform(),
            "processor": platform.machine(),
        },
    }
    files["build_results.json"] = (json.dumps(results, indent=2, sort_keys=True) + "\n").encode()
    folder = Path(out_dir) / state.mission.name
    if check_only:
        return BuildResult(
            state.mission.name,
            folder,
            state.verdict,
            ctx.timings,
            tuple(differences(folder, files)),
        )
    write_atomically(folder, files)
    return BuildResult(state.mission.name, folder, state.verdict, ctx.timings)
