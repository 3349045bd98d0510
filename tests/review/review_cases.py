"""The review tests' missions: a small mission and copies of it with one edit each.

`data/pair.yaml` is one station, two drones and three explicit targets (a build takes about
a second). The edits: target `c` moved 5 m north, drone `d2`'s capacity 2 → 1, the
separation 1 → 2 m; and a comment added (no
change to the mission). Each variant keeps the mission's name, so `build --check` of a variant
compares it with the base build's folder.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BASE = Path(__file__).resolve().parent / "data" / "pair.yaml"

EDITS = {
    "moved": (
        "{name: c, min: [15.7, 1.7, 4.7], max: [16.3, 2.3, 5.3]}",
        "{name: c, min: [15.7, 6.7, 4.7], max: [16.3, 7.3, 5.3]}",
    ),
    "capacity": ("{name: d2, start: st, capacity: 2,", "{name: d2, start: st, capacity: 1,"),
    "separation": ("separation: 1.0 m", "separation: 2.0 m"),
    "comment": ("mission: pair\n", "# reviewed\nmission: pair\n"),
}


def run_cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    """`missionc ARGS` in a fresh process, with CI=true."""
    return subprocess.run(
        [sys.executable, "-m", "missionc.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env={"CI": "true", "PATH": "/usr/bin:/bin"},
        timeout=600,
    )


def edited(tmp: Path, name: str) -> Path:
    """The base mission with one edit, written as `tmp/<name>/pair.yaml`."""
    old, new = EDITS[name]
    text = BASE.read_text(encoding="utf-8")
    assert text.count(old) == 1, old
    path = tmp / name / "pair.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path
