"""Command line: thin click commands over `missionc.api`.

Exit codes: 0 ok, 1 invalid or unsatisfiable mission (diagnostics printed), 2 usage or
internal error. A user error never prints a traceback.
"""

from __future__ import annotations

import sys
import traceback
from collections.abc import Callable, Sequence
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

F = TypeVar("F", bound=Callable[..., Any])

FORMAT = click.option(
    "--format",
    "fmt",
    type=click.Choice(["human", "json", "github"]),
    default="human",
    show_default=True,
    help="How diagnostics are printed.",
)


def _print_diagnostics(diags: Sequence[Diagnostic], fmt: str) -> None:
    if not diags:
        return
    if fmt == "json":
        click.echo(render_json(diags), err=True)
    elif fmt == "github":
        click.echo(render_github(diags))
    else:
        sources: dict[str, str] = {}
        for d in diags:
            if d.span and d.span.file not in sources:
                try:
                    sources[d.span.file] = Path(d.span.file).read_text(encoding="utf-8")
                except (OSError, UnicodeDecodeError):
                    pass
        click.echo(render_human(diags, sources), err=True)


def _run(fmt: str, fn: Callable[[], int]) -> None:
    """Run a command body, mapping MissionError to exit 1 and anything else to exit 2."""
    try:
        code = fn()
    except MissionError as exc:
        _print_diagnostics(exc.diagnostics, fmt)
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
        for f in files:
            try:
                result = api.check(f)
            except MissionError as exc:
                errors.extend(exc.diagnostics)
                continue
            _print_diagnostics(result.warnings, fmt)
            if not wanted:
                click.echo(result.summary)
            for kind in wanted:
                sys.stdout.write(api.emit_ir(result.mission, kind))
        if errors:
            raise MissionError(errors)
        return 0

    _run(fmt, body)


@main.command(name="explain")
@click.argument("code", required=False)
def explain_cmd(code: str | None) -> None:
    """Print what diagnostic CODE (e.g. MC204) means and how to fix it."""
    if code is None:
        for c in known_codes():
            page = explain(c) or ""
            title = page.splitlines()[0].lstrip("# ") if page else c
            click.echo(title)
        return
    text = explain(code)
    if text is None:
        click.echo(f"unknown diagnostic code {code!r}; `missionc explain` lists them", err=True)
        sys.exit(2)
    click.echo(text.rstrip())


if __name__ == "__main__":
    main()
