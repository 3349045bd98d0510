"""`missionc dump`: the MCAP log as text, and `git diff` through it as a textconv driver."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from review_cases import run_cli

from missionc.review.dump import dump_mcap


def test_dump_of_identical_builds_is_identical(pair_builds: dict[str, Path]) -> None:
    a = dump_mcap((pair_builds["base"] / "trajectory.mcap").read_bytes())
    b = dump_mcap((pair_builds["rebuild"] / "trajectory.mcap").read_bytes())
    assert a == b
    c = dump_mcap((pair_builds["separation"] / "trajectory.mcap").read_bytes())
    assert a != c


def test_one_line_per_message(pair_builds: dict[str, Path]) -> None:
    from mcap.reader import make_reader

    data = (pair_builds["base"] / "trajectory.mcap").read_bytes()
    lines = dump_mcap(data).splitlines()
    with (pair_builds["base"] / "trajectory.mcap").open("rb") as f:
        count = sum(1 for _ in make_reader(f).iter_messages())
    messages = [line for line in lines if not line.startswith("metadata\t")]
    assert len(messages) == count
    topic, t, payload = messages[0].split("\t")
    assert topic.startswith("/") and t == "0.000000000"
    json.loads(payload)
    times = [float(line.split("\t")[1]) for line in messages]
    assert times == sorted(times)
    # numbers as the log wrote them: 1e-7 degree coordinates stay exact
    fix = next(line for line in messages if "/location" in line)
    assert re.search(r'"latitude":-?\d+\.\d{7}[,}]', fix), fix


def test_dump_cli_and_damaged_file(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    path = pair_builds["base"] / "trajectory.mcap"
    r = run_cli("dump", str(path))
    assert r.returncode == 0, r.stderr
    assert r.stdout == dump_mcap(path.read_bytes())
    broken = tmp_path / "broken.mcap"
    data = path.read_bytes()
    broken.write_bytes(data[: len(data) // 2])
    r = run_cli("dump", str(broken))
    assert r.returncode == 2 and "not a readable MCAP log" in r.stderr
    assert "Traceback" not in r.stderr


def _git(repo: Path, *args: str) -> str:
    r = subprocess.run(
        ["git", "-c", "user.name=t", "-c", "user.email=t@example.org", *args],
        cwd=repo,
        capture_output=True,
        text=True,
        env={"PATH": "/usr/bin:/bin", "HOME": str(repo), "GIT_CONFIG_NOSYSTEM": "1"},
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_git_diff_uses_the_textconv_driver(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    if shutil.which("git", path="/usr/bin:/bin") is None:
        pytest.skip("git is not installed")
    repo = tmp_path / "repo"
    repo.mkdir()
    _git(repo, "init", "-q")
    # the README's two lines, with this interpreter standing for the installed `missionc`
    (repo / ".gitattributes").write_text("*.mcap diff=mcap\n")
    _git(repo, "config", "diff.mcap.textconv", f"{sys.executable} -m missionc.cli dump")
    shutil.copy(pair_builds["base"] / "trajectory.mcap", repo / "trajectory.mcap")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "base")
    shutil.copy(pair_builds["separation"] / "trajectory.mcap", repo / "trajectory.mcap")
    out = _git(repo, "diff")
    assert "Binary files" not in out
    removed = [line for line in out.splitlines() if line.startswith("-/drones/d2/pose\t")]
    added = [line for line in out.splitlines() if line.startswith("+/drones/d2/pose\t")]
    assert removed and added
    # d1 flies the same: none of its poses changed
    assert not any(
        line[1:].startswith("/drones/d1/pose\t") for line in out.splitlines() if line[:1] in "+-"
    )
