"""A build folder is data, never a pointer: the build copies its inputs into source/ and
records paths relative to the folder; `missionc replan` reads only what is inside the folder
(a moved folder whose mission file is gone replans; a tampered build_results.json or manifest
yields a diagnostic and prints nothing of the file it points at); damaged folders are MC606,
not tracebacks; `build --check` verifies every file and folder, later replans included, and
flags symbolic links."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path

import pytest
from build_cases import ROOT, run_cli

from missionc import api
from missionc.diagnostics import MissionError

SMALL = ROOT / "tests" / "build" / "data" / "small.yaml"
SECRET = "missionc-test-secret-4f1c"
"""Put in the environment of the commands: it must never be printed."""


def _cli(*args: str) -> tuple[int, str]:
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, "-m", "missionc.cli", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env={"CI": "true", "PATH": "/usr/bin:/bin", "MISSIONC_SECRET": SECRET},
        timeout=900,
    )
    return r.returncode, r.stdout + r.stderr


@pytest.fixture(scope="module")
def small_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The small mission built from a copy in its own folder, then that copy deleted and the
    build folder moved: nothing outside the folder is left to read."""
    work = tmp_path_factory.mktemp("small")
    (work / "missions").mkdir()
    mission = work / "missions" / "small.yaml"
    shutil.copy(SMALL, mission)
    api.build(mission, work / "out")
    mission.unlink()
    (work / "missions").rmdir()
    moved = work / "elsewhere"
    (work / "out").rename(moved)
    return moved / "small"


def _copy(build: Path, tmp_path: Path) -> Path:
    copy = tmp_path / "b" / build.name
    shutil.copytree(build, copy, symlinks=True)
    return copy


def test_the_build_copies_its_mission_into_source(small_build: Path) -> None:
    manifest = json.loads((small_build / "manifest.json").read_bytes())
    assert manifest["source"] == {"mission": "source/small.yaml", "files": ["source/small.yaml"]}
    data = (small_build / "source" / "small.yaml").read_bytes()
    assert data == SMALL.read_bytes()
    assert manifest["artefacts"]["source/small.yaml"] == hashlib.sha256(data).hexdigest()
    assert manifest["mission"]["source_sha256"] == hashlib.sha256(data).hexdigest()
    results = json.loads((small_build / "build_results.json").read_bytes())
    assert results["source"] == "source/small.yaml"
    assert str(ROOT) not in (small_build / "build_results.json").read_text()


def test_a_moved_build_whose_mission_file_is_gone_replans(
    small_build: Path, tmp_path: Path
) -> None:
    copy = _copy(small_build, tmp_path)
    [(folder, summary)] = api.replan(copy, ["d1 fails at 10"])
    assert folder == copy / "replan" / "drone_failure-d1-10s"
    assert "verified" in summary
    [(chained, _)] = api.replan(folder, ["drone_delay d2 40 5"])
    assert (chained / "manifest.json").is_file()
    stale = api.build(SMALL, copy.parent, check_only=True).stale
    assert stale == (), stale  # the later replans are verified, not extra


def test_a_source_path_in_build_results_is_never_read(small_build: Path, tmp_path: Path) -> None:
    copy = _copy(small_build, tmp_path)
    (copy / "build_results.json").write_text(json.dumps({"source": "/proc/self/environ"}))
    code, out = _cli_in_process("replan", str(copy), "--event", "d1 fails at 10")
    assert code == 0, out
    assert "SHELL=" not in out and "PATH=" not in out


def _cli_in_process(*args: str) -> tuple[int, str]:
    """`missionc ARGS` in this process (click's runner): exit code and everything printed."""
    from click.testing import CliRunner

    from missionc.cli import main

    r = CliRunner().invoke(main, list(args))
    return r.exit_code, r.output


@pytest.mark.parametrize(
    "tamper",
    [
        "mission path outside",
        "mission path absolute",
        "mission file a symlink",
        "source folder a symlink",
        "mission hash missing",
        "mission changed",
    ],
)
def test_a_tampered_manifest_is_mc606_and_prints_nothing_of_what_it_names(
    small_build: Path, tmp_path: Path, tamper: str
) -> None:
    copy = _copy(small_build, tmp_path)
    secret = tmp_path / "secret.yaml"  # what a tampered folder points at: a YAML file
    secret.write_text(f"mission: stolen\npassword: {SECRET}\n")
    manifest = json.loads((copy / "manifest.json").read_bytes())
    if tamper == "mission path outside":
        manifest["source"]["mission"] = "source/../../secret.yaml"
    elif tamper == "mission path absolute":
        manifest["source"]["mission"] = str(secret)
    elif tamper == "mission file a symlink":
        (copy / "source" / "small.yaml").unlink()
        (copy / "source" / "small.yaml").symlink_to(secret)
    elif tamper == "source folder a symlink":
        shutil.rmtree(copy / "source")
        (copy / "source").symlink_to(tmp_path)
        manifest["source"]["mission"] = "source/secret.yaml"
        manifest["artefacts"]["source/secret.yaml"] = hashlib.sha256(
            secret.read_bytes()
        ).hexdigest()
    elif tamper == "mission hash missing":
        del manifest["artefacts"]["source/small.yaml"]
    else:
        (copy / "source" / "small.yaml").write_text(f"# {SECRET}\n" + SMALL.read_text())
    (copy / "manifest.json").write_text(json.dumps(manifest))
    code, out = _cli_in_process("replan", str(copy), "--event", "d1 fails at 10")
    assert code == 1 and "MC606" in out, out
    assert SECRET not in out


def test_a_tampered_folder_never_prints_the_environment(small_build: Path, tmp_path: Path) -> None:
    """The review's case: the mission copy a link to /proc/self/environ (a regular file)."""
    copy = _copy(small_build, tmp_path)
    (copy / "source" / "small.yaml").unlink()
    (copy / "source" / "small.yaml").symlink_to("/proc/self/environ")
    code, out = _cli("replan", str(copy), "--event", "d1 fails at 10")
    assert code == 1 and "MC606" in out, out
    assert SECRET not in out and "PATH=" not in out


@pytest.mark.parametrize(
    ("rel", "content", "words"),
    [
        ("manifest.json", "[]", "not a missionc manifest"),
        ("manifest.json", "{}", "not a missionc manifest"),
        ("manifest.json", "{not json", "is not JSON"),
        ("manifest.json", None, "gone or unreadable"),
        ("state/trajectory.json", "NaN", "changed since the build"),
        ("build_results.json", "{}", None),
    ],
    ids=[
        "manifest []",
        "manifest {}",
        "manifest not JSON",
        "no manifest",
        "trajectory NaN",
        "build_results {}",
    ],
)
def test_a_damaged_folder_is_mc606_not_a_traceback(
    small_build: Path, tmp_path: Path, rel: str, content: str | None, words: str | None
) -> None:
    copy = _copy(small_build, tmp_path)
    if content is None:
        (copy / rel).unlink()
    else:
        (copy / rel).write_text(content)
    if words is None:  # build_results.json is not read
        api.replan(copy, ["d1 fails at 10"])
        return
    with pytest.raises(MissionError) as err:
        api.replan(copy, ["d1 fails at 10"])
    [d] = err.value.diagnostics
    assert d.code == "MC606" and words in d.message and d.hint


def test_nan_in_the_state_is_mc606_even_with_its_hash(small_build: Path, tmp_path: Path) -> None:
    copy = _copy(small_build, tmp_path)
    path = copy / "state" / "trajectory.json"
    text = path.read_text()
    first = text.index("[", text.index('"positions"') + 12) + 1
    path.write_text(text[:first] + "NaN" + text[text.index(",", first) :])
    manifest = json.loads((copy / "manifest.json").read_bytes())
    manifest["artefacts"]["state/trajectory.json"] = hashlib.sha256(path.read_bytes()).hexdigest()
    (copy / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(MissionError) as err:
        api.replan(copy, ["d1 fails at 10"])
    [d] = err.value.diagnostics
    assert d.code == "MC606" and "NaN is not a JSON number" in d.message


def test_check_flags_tampering_of_every_kind(small_build: Path, tmp_path: Path) -> None:
    copy = _copy(small_build, tmp_path)
    [(later, _)] = api.replan(copy, ["d1 fails at 10"])
    assert api.build(SMALL, copy.parent, check_only=True).stale == ()
    shutil.copytree(later, copy / "replan" / "injected")  # a replan where none was made
    (copy / "notes").symlink_to("/etc/passwd")  # an extra symbolic link
    report = copy / "report.html"
    report.rename(copy / "report.orig")
    report.symlink_to("report.orig")  # a file replaced by a symbolic link
    os.mkfifo(copy / "pipe")
    (copy / "empty").mkdir()
    (later / "state" / "plan.json").write_bytes(b"{}")  # a later replan's file changed
    stale = api.build(SMALL, copy.parent, check_only=True).stale
    assert set(stale) >= {
        "symlink  notes",
        "symlink  report.html",
        "extra    report.orig",
        "special  pipe",
        "extra    empty/",
        "changed  replan/drone_failure-d1-10s/state/plan.json",
    }, stale
    assert any(line.startswith("invalid  replan/injected/") for line in stale), stale


def test_a_replan_folder_that_is_not_a_replan_is_flagged(small_build: Path, tmp_path: Path) -> None:
    copy = _copy(small_build, tmp_path)
    (copy / "replan" / "fake").mkdir(parents=True)
    (copy / "replan" / "fake" / "manifest.json").write_text('{"replan": {}}')
    stale = api.build(SMALL, copy.parent, check_only=True).stale
    assert len(stale) == 1 and stale[0].startswith("invalid  replan/fake/ (MC606"), stale


def test_os_errors_of_the_cli_are_diagnostics(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("in the way")
    r = run_cli("build", str(SMALL), "-o", str(tmp_path / "file" / "out"))
    assert r.returncode == 1 and "MC505" in r.stderr and "Traceback" not in r.stderr, r.stderr
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "small").write_text("my notes")
    r = run_cli("build", str(SMALL), "-o", str(tmp_path / "out"))
    assert r.returncode == 1 and "MC504" in r.stderr, r.stderr
    assert (tmp_path / "out" / "small").read_text() == "my notes"


def test_drone_names_that_are_no_solver_names_build(tmp_path: Path) -> None:
    mission = tmp_path / "m.yaml"
    mission.write_text(SMALL.read_text().replace("d2", "d__2"))
    r = run_cli("build", str(mission), "-o", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr


SMALL_GEO = ROOT / "tests" / "build" / "data" / "small_geo.yaml"
"""The small mission with its towers in a CSV beside it (survey/towers.csv)."""


@pytest.fixture(scope="module")
def geo_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The small surveyed mission built from a copy of it and its CSV, then both deleted and
    the build folder moved."""
    work = tmp_path_factory.mktemp("geo")
    mission = work / "missions" / "small_geo.yaml"
    (mission.parent / "survey").mkdir(parents=True)
    shutil.copy(SMALL_GEO, mission)
    shutil.copy(SMALL_GEO.parent / "survey" / "towers.csv", mission.parent / "survey")
    api.build(mission, work / "out")
    shutil.rmtree(work / "missions")
    (work / "out").rename(work / "elsewhere")
    return work / "elsewhere" / "small_geo"


def test_the_build_copies_its_tower_csv_into_source(geo_build: Path) -> None:
    manifest = json.loads((geo_build / "manifest.json").read_bytes())
    csv = (SMALL_GEO.parent / "survey" / "towers.csv").read_bytes()
    assert manifest["source"] == {
        "mission": "source/small_geo.yaml",
        "files": ["source/small_geo.yaml", "source/survey/towers.csv"],
    }
    assert (geo_build / "source" / "survey" / "towers.csv").read_bytes() == csv
    sha = hashlib.sha256(csv).hexdigest()
    assert manifest["artefacts"]["source/survey/towers.csv"] == sha
    assert manifest["mission"]["inputs"] == [{"path": "survey/towers.csv", "sha256": sha}]
    for name in ("manifest.json", "build_results.json", "runsheet.md", "report.html"):
        assert str(geo_build.parent.parent) not in (geo_build / name).read_text(), name


def test_a_moved_build_with_a_tower_csv_replans(geo_build: Path, tmp_path: Path) -> None:
    copy = _copy(geo_build, tmp_path)
    [(folder, summary)] = api.replan(copy, ["d1 fails at 10"])
    assert "verified" in summary and (folder / "manifest.json").is_file()


def _rehash(copy: Path, manifest: dict[str, object]) -> None:
    """Make the manifest agree with the source/ copy as it is now (a thorough tampering)."""
    artefacts = manifest["artefacts"]
    assert isinstance(artefacts, dict)
    for rel in list(artefacts):
        path = copy / rel
        if rel.startswith("source/") and path.is_file() and not path.is_symlink():
            artefacts[rel] = hashlib.sha256(path.read_bytes()).hexdigest()
    mission = manifest["mission"]
    assert isinstance(mission, dict)
    mission["source_sha256"] = artefacts["source/small_geo.yaml"]
    (copy / "manifest.json").write_text(json.dumps(manifest))


@pytest.mark.parametrize("tamper", ["csv changed", "csv a symlink", "csv outside", "csv absolute"])
def test_a_tower_csv_is_read_from_source_only(geo_build: Path, tmp_path: Path, tamper: str) -> None:
    """Whatever the folder says, the CSV is read from its source/, as hashed, or not at all:
    a tampered mission copy naming a file outside (with every hash made to agree) is MC606
    and nothing of that file is printed."""
    copy = _copy(geo_build, tmp_path)
    secret = tmp_path / "secret.csv"
    secret.write_text(f"name,lat,lon,ground,height\n{SECRET},50.0,4.0,10,9\n")
    manifest = json.loads((copy / "manifest.json").read_bytes())
    stored = copy / "source" / "survey" / "towers.csv"
    mission = copy / "source" / "small_geo.yaml"
    if tamper == "csv changed":
        stored.write_text(stored.read_text().replace("tb,", f"{SECRET},"))
    elif tamper == "csv a symlink":
        stored.unlink()
        stored.symlink_to(secret)
        _rehash(copy, manifest)
    else:
        ref = "../../secret.csv" if tamper == "csv outside" else str(secret)
        mission.write_text(mission.read_text().replace("survey/towers.csv", ref))
        _rehash(copy, manifest)
    code, out = _cli_in_process("replan", str(copy), "--event", "d1 fails at 10")
    assert code == 1 and ("MC606" in out or "MC231" in out), out
    assert SECRET not in out


def test_check_of_a_build_with_a_tower_csv_is_up_to_date_until_its_copy_changes(
    tmp_path: Path,
) -> None:
    api.build(SMALL_GEO, tmp_path)
    assert api.build(SMALL_GEO, tmp_path, check_only=True).stale == ()
    (tmp_path / "small_geo" / "source" / "survey" / "towers.csv").write_text("name\n")
    stale = api.build(SMALL_GEO, tmp_path, check_only=True).stale
    assert stale == ("changed  source/survey/towers.csv",), stale
