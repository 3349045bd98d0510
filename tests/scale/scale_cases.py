"""Missions and helpers of the scale tests: tiny generated lines, the two-station mission,
folder comparison (every artefact but build_results.json)."""

from __future__ import annotations

import json
from pathlib import Path

from missionc.generate import LineScenario, line_mission

HERE = Path(__file__).resolve().parent
TWO_STATIONS = HERE / "data" / "two_stations.yaml"


def tiny_line(folder: Path, seed: int, *, drones: int = 1, length: float = 60.0) -> Path:
    """A one-span generated line of `length` metres (4–6 diverters) written into `folder`."""
    g = line_mission(
        LineScenario(spans=1, drones=drones, capacity=3, seed=seed, span_length=length)
    )
    path = folder / f"{g.name}.yaml"
    path.write_text(g.text, encoding="utf-8")
    return path


def artefacts(folder: Path) -> dict[str, bytes]:
    """Every file of a build folder but the unstable build_results.json."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != "build_results.json"
    }


def cache_stats(folder: Path) -> dict[str, dict[str, int]]:
    stats: dict[str, dict[str, int]] = json.loads((folder / "build_results.json").read_text())[
        "cache"
    ]
    return stats


def moved(text: str, old: str, new: str) -> str:
    """`text` with the one occurrence of `old` replaced by `new`."""
    assert text.count(old) == 1, old
    return text.replace(old, new)
