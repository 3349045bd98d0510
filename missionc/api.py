"""Library entry points behind the CLI: check(), build(), ... → typed results.

Each function raises `MissionError` for invalid or unsatisfiable missions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import click

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.dump import dump_ir
from missionc.ir.mission import Mission
from missionc.summary import summarise
from missionc.syntax.load import load_mission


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
    """Canonical text of one intermediate form of `mission`."""
    if kind == "mission":
        return dump_ir(mission).decode("utf-8")
    raise MissionError([])
