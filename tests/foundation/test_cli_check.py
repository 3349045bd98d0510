"""`missionc check`: exit codes, output formats, deterministic IR dumps, explain."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from click.testing import CliRunner

from missionc.cli import main

ROOT = Path(__file__).resolve().parents[2]
MOCKUP = str(ROOT / "fixtures" / "paper_mockup.yaml")
BROKEN = str(ROOT / "fixtures" / "invalid" / "MC203.yaml")


def test_check_prints_summary() -> None:
    r = CliRunner().invoke(main, ["check", MOCKUP])
    assert r.exit_code == 0, r.output
    assert "targets     8" in r.output
    assert "2 active, 1 reserve" in r.output


def test_check_invalid_exits_1_without_traceback() -> None:
    r = CliRunner().invoke(main, ["check", BROKEN])
    assert r.exit_code == 1
    assert "error[MC203]" in r.output and "Traceback" not in r.output
    assert "^" in r.output and "hint:" in r.output


def test_check_collects_errors_of_all_files() -> None:
    other = str(ROOT / "fixtures" / "invalid" / "MC207.yaml")
    r = CliRunner().invoke(main, ["check", "--format", "json", BROKEN, other])
    assert r.exit_code == 1
    codes = sorted(d["code"] for d in json.loads(r.output))
    assert codes == ["MC203", "MC207"]


def test_github_format() -> None:
    r = CliRunner().invoke(main, ["check", "--format", "github", BROKEN])
    assert r.exit_code == 1
    assert r.output.startswith("::error file=")
    assert "line=9,col=41,title=MC203" in r.output


def test_missing_file_is_a_diagnostic() -> None:
    r = CliRunner().invoke(main, ["check", "does/not/exist.yaml"])
    assert r.exit_code == 1
    assert "MC105" in r.output


def test_usage_error_exits_2() -> None:
    r = CliRunner().invoke(main, ["check", "--emit-ir", "bogus", MOCKUP])
    assert r.exit_code == 2


def test_emit_ir_mission_is_byte_identical_across_processes() -> None:
    cmd = [sys.executable, "-m", "missionc.cli", "check", "--emit-ir", "mission", MOCKUP]
    a = subprocess.run(cmd, capture_output=True, check=True, cwd=ROOT).stdout
    b = subprocess.run(cmd, capture_output=True, check=True, cwd=ROOT).stdout
    assert a == b
    data = json.loads(a)
    assert data["name"] == "paper_mockup" and len(data["targets"]) == 8


def test_explain() -> None:
    r = CliRunner().invoke(main, ["explain", "MC204"])
    assert r.exit_code == 0 and r.output.startswith("# MC204")
    r = CliRunner().invoke(main, ["explain", "MC999"])
    assert r.exit_code == 2
    listing = CliRunner().invoke(main, ["explain"]).output
    assert "MC101" in listing and "MC220" in listing
