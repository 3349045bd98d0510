"""`missionc diff` and `missionc dump`: click commands, registered by `missionc.cli`.

Exit codes of `diff`: 0 nothing meaningful changed, 1 something did, 2 usage or error (a
folder that is not a build included). `dump`: 0, or 2 when the file cannot be read.
"""

from __future__ import annotations

import sys
import traceback
from pathlib import Path

import click

from missionc.diagnostics import MissionError, render_human


def _fail(message: str) -> None:
    click.echo(f"missionc: {message}", err=True)
    sys.exit(2)


@click.command(name="diff")
@click.argument("old", type=click.Path(file_okay=False, exists=True))
@click.argument("new", type=click.Path(file_okay=False, exists=True))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["human", "markdown", "json"]),
    default="human",
    show_default=True,
    help="Terminal text, a pull-request comment, or JSON.",
)
@click.option(
    "--position-tolerance",
    type=click.FloatRange(min=0),
    default=0.01,
    show_default=True,
    help="Metres: position, distance and robustness differences up to this are not changes.",
)
@click.option(
    "--time-tolerance",
    type=click.FloatRange(min=0),
    default=0.01,
    show_default=True,
    help="Seconds: time differences (and mission item parameters) up to this are not changes.",
)
@click.option(
    "--plot",
    "plot_dir",
    type=click.Path(file_okay=False),
    default=None,
    help="Also draw old and new on the same axes into DIR (top.svg, profile.svg, timeline.svg).",
)
def diff_cmd(
    old: str,
    new: str,
    fmt: str,
    position_tolerance: float,
    time_tolerance: float,
    plot_dir: str | None,
) -> None:
    """What changed from build folder OLD to build folder NEW (e.g. build-main/paper_mockup
    build/paper_mockup): plan, flights, verdict, artefacts. Exit 0: no change, 1: changed."""
    try:
        from missionc.review import api

        d = api.diff(old, new, position_tolerance, time_tolerance, plot_dir)
        click.echo(api.render(d, fmt), nl=False)
    except MissionError as exc:
        click.echo(render_human(exc.diagnostics, {}), err=True)
        sys.exit(2)
    except Exception:  # an internal error is a bug: say so, with the trace for the report
        _fail(
            "internal error (this is a bug in missionc, please report it):\n"
            + traceback.format_exc()
        )
    sys.exit(1 if d.changed else 0)


@click.command(name="dump")
@click.argument("file", type=click.Path(dir_okay=False, exists=True))
def dump_cmd(file: str) -> None:
    """Print the MCAP log FILE as text, one line per message (topic, log time, canonical
    JSON): a git textconv driver for `*.mcap` (see the README)."""
    from missionc.review.dump import dump_lines

    try:
        data = Path(file).read_bytes()
        out = sys.stdout
        for line in dump_lines(data):
            out.write(line + "\n")
    except BrokenPipeError:
        sys.exit(0)
    except Exception as exc:  # not an MCAP file, or a damaged one
        _fail(f"{file}: not a readable MCAP log ({type(exc).__name__}: {exc})")
