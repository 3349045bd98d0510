"""One real build of the mock-up per test session, shared by the build tests."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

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


@pytest.fixture(scope="session")
def mockup_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("build-a")
    r = run_cli("build", str(MOCKUP), "-o", str(out), "--emit-ir", "plan,stl")
    assert r.returncode == 0, r.stderr + r.stdout
    return out / "paper_mockup"
