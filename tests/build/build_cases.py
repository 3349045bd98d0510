"""The build tests' mission and command runner (a module of its own: several test folders
have a conftest, so tests import helpers from here, not from `conftest`)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MOCKUP = ROOT / "fixtures" / "paper_mockup.yaml"


def run_cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    """`missionc ARGS` in a fresh process (as CI runs it), with CI=true."""
    return subprocess.run(
        [sys.executable, "-m", "missionc.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env={"CI": "true", "PATH": "/usr/bin:/bin"},
        timeout=900,
    )
