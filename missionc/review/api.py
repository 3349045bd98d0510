"""Library entry points of the review commands: diff two build folders, render the diff,
draw old and new on the same axes.

Input: folder paths and tolerances. Output: a `BuildDiff` (and SVG files with `plot_dir`).
Raises `MissionError` (MC607, MC606) when a folder is not a readable build.
"""

from __future__ import annotations

from pathlib import Path

from missionc.review.build_data import read_build
from missionc.review.build_files import FolderFiles
from missionc.review.diff import (
    POSITION_TOLERANCE,
    TIME_TOLERANCE,
    BuildDiff,
    Tolerances,
    diff_builds,
)
from missionc.review.diff_render import RENDERERS


def diff(
    old: str | Path,
    new: str | Path,
    position_tolerance: float = POSITION_TOLERANCE,
    time_tolerance: float = TIME_TOLERANCE,
    plot_dir: str | Path | None = None,
) -> BuildDiff:
    """The diff of two build folders; with `plot_dir`, also the comparison pictures."""
    a = read_build(FolderFiles(Path(old)), str(old))
    b = read_build(FolderFiles(Path(new)), str(new))
    d = diff_builds(a, b, Tolerances(position_tolerance, time_tolerance))
    if plot_dir is not None:
        from missionc.review.pictures import comparison_pictures

        out = Path(plot_dir)
        out.mkdir(parents=True, exist_ok=True)
        for name, data in comparison_pictures(a, b).items():
            (out / name).write_bytes(data)
    return d


def render(d: BuildDiff, fmt: str) -> str:
    return RENDERERS[fmt](d)


def change_summary(folder: Path, files: dict[str, bytes]) -> str:
    """For `build --check`: what changed from the build on disk in `folder` to the build
    just made in memory (`files`), as `missionc diff` prints it; a note when the folder on
    disk cannot be read as a build."""
    from missionc.diagnostics import MissionError

    try:
        old = read_build(FolderFiles(folder), f"{folder} (on disk)")
        new = read_build(files, "this build")
        return RENDERERS["human"](diff_builds(old, new))
    except MissionError as exc:
        return f"cannot say what changed: {exc.diagnostics[0].message}\n"
