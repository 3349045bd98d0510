"""One real build of the mock-up per test session, shared by the build tests."""

from __future__ import annotations

from pathlib import Path

import pytest
from build_cases import MOCKUP, run_cli


@pytest.fixture(scope="session")
def mockup_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("build-a")
    r = run_cli("build", str(MOCKUP), "-o", str(out), "--emit-ir", "plan,stl")
    assert r.returncode == 0, r.stderr + r.stdout
    return out / "paper_mockup"
