"""`missionc build`: artefacts, reproducibility, --check, atomic failure, --jobs."""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

from build_cases import MOCKUP, ROOT, run_cli

from missionc.review.build_files import is_derived


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_build_writes_every_artefact(mockup_build: Path) -> None:
    files = _files(mockup_build)
    assert {
        "manifest.json",
        "build_results.json",
        "trajectory.mcap",
        "ir/plan.json",
        "ir/stl.txt",
    } <= set(files)
    manifest = json.loads(files["manifest.json"])
    assert manifest["verification"]["satisfied"] is True
    assert manifest["verification"]["robustness"] >= manifest["verification"]["epsilon"]
    for drone in ("d1", "d2"):
        assert any(f.startswith(f"{drone}/sortie-") and f.endswith(".plan") for f in files)
        assert any(f.startswith(f"{drone}/sortie-") and f.endswith(".waypoints") for f in files)
        assert f"{drone}/trajectory.csv" in files
    assert not any(p.name.endswith(".tmp") for p in mockup_build.parent.iterdir())


def test_second_build_in_another_process_is_byte_identical(
    mockup_build: Path, tmp_path: Path
) -> None:
    r = run_cli("build", str(MOCKUP), "-o", str(tmp_path), "--emit-ir", "plan,stl")
    assert r.returncode == 0, r.stderr
    a, b = _files(mockup_build), _files(tmp_path / "paper_mockup")
    a.pop("build_results.json")
    b.pop("build_results.json")
    assert sorted(a) == sorted(b)
    assert [k for k in a if a[k] != b[k]] == []


def test_check_detects_stale_artefacts(mockup_build: Path, tmp_path: Path) -> None:
    copy = tmp_path / "out"
    shutil.copytree(mockup_build, copy / "paper_mockup")
    r = run_cli("build", "--check", str(MOCKUP), "-o", str(copy), "--emit-ir", "plan,stl")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "up to date" in r.stdout
    # a crew's replan in the folder is not the build's: still up to date
    r = run_cli("replan", str(copy / "paper_mockup"), "--event", "d2 fails at 50")
    assert r.returncode == 0, r.stdout + r.stderr
    r = run_cli("build", "--check", str(MOCKUP), "-o", str(copy), "--emit-ir", "plan,stl")
    assert r.returncode == 0 and "up to date" in r.stdout, r.stdout + r.stderr
    (copy / "paper_mockup" / "manifest.json").write_text("{}\n")
    (copy / "paper_mockup" / "extra.txt").write_text("x")
    r = run_cli("build", "--check", str(MOCKUP), "-o", str(copy), "--emit-ir", "plan,stl")
    assert r.returncode == 1
    assert "changed  manifest.json" in r.stdout and "extra    extra.txt" in r.stdout


def test_failed_build_leaves_previous_output_untouched(mockup_build: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    shutil.copytree(mockup_build, out / "paper_mockup")
    before = _files(out / "paper_mockup")
    # the same mission with a waypoint tolerance so loose that straight legs cut the wire
    text = MOCKUP.read_text().replace(
        "cruise_speed: 1.5 m/s}", "cruise_speed: 1.5 m/s, path_tolerance: 50}"
    )
    assert "path_tolerance: 50" in text
    broken = tmp_path / "paper_mockup.yaml"
    broken.write_text(text)
    r = run_cli("build", str(broken), "-o", str(out))
    assert r.returncode == 1, r.stdout + r.stderr
    assert "error[MC" in r.stderr and "Traceback" not in r.stderr
    assert _files(out / "paper_mockup") == before
    # beside it only the build cache, with the stages that ran as whole entries
    assert sorted(p.name for p in out.iterdir()) == [".missionc-cache", "paper_mockup"]
    cached = [p for p in (out / ".missionc-cache").rglob("*") if p.is_file()]
    assert cached and all(p.suffix == ".entry" for p in cached)


def test_invalid_mission_exits_1_and_writes_nothing(tmp_path: Path) -> None:
    r = run_cli("build", str(ROOT / "fixtures" / "invalid" / "MC206.yaml"), "-o", str(tmp_path))
    assert r.returncode == 1
    assert "error[MC206]" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_build_replans_the_mission_file_events(mockup_build: Path) -> None:
    replan = mockup_build / "replan" / "d1_lost"
    manifest = json.loads((replan / "manifest.json").read_bytes())
    assert manifest["verification"]["satisfied"] is True
    record = json.loads((replan / "replan.json").read_bytes())
    assert record["event"]["drone"] == "d1"


def test_replan_command_writes_a_verified_build(mockup_build: Path, tmp_path: Path) -> None:
    copy = tmp_path / "paper_mockup"
    shutil.copytree(mockup_build, copy)
    r = run_cli("replan", str(copy), "--event", "d1 fails at 65 land_here")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "verified" in r.stdout
    folders = [p.name for p in (copy / "replan").iterdir()]
    assert len(folders) == 2
    r = run_cli("replan", str(copy), "--event", "d9 fails at 65")
    assert r.returncode == 1 and "error[MC604]" in r.stderr and "Traceback" not in r.stderr


def test_contingency_table(tmp_path: Path) -> None:
    r = run_cli("build", str(MOCKUP), "-o", str(tmp_path), "--contingencies")
    assert r.returncode == 0, r.stderr
    assert "contingencies" in r.stdout and "absorbed" in r.stdout
    folder = tmp_path / "paper_mockup"
    manifest = json.loads((folder / "manifest.json").read_bytes())
    table = manifest["contingencies"]
    assert table["mode"] == "replan" and table["all_absorbed"] is True
    for row in table["rows"]:
        assert row["outcome"] == "verified"
        replanned = folder / row["folder"]
        assert (replanned / "manifest.json").is_file() and (replanned / "replan.json").is_file()
        assert list(replanned.glob("*/sortie-*.plan"))
        sha = hashlib.sha256((replanned / "manifest.json").read_bytes()).hexdigest()
        assert manifest["artefacts"][f"{row['folder']}/manifest.json"] == sha


def _valid_manifest(data: bytes) -> dict[str, object]:
    import jsonschema

    schema = json.loads((ROOT / "schemas" / "manifest.schema.json").read_text())
    doc = json.loads(data)
    jsonschema.validate(doc, schema)
    assert isinstance(doc, dict)
    return doc


def test_manifest_records_the_event_replans(mockup_build: Path) -> None:
    manifest = _valid_manifest((mockup_build / "manifest.json").read_bytes())
    replans = manifest["replans"]
    assert isinstance(replans, dict) and set(replans) == {"d1_lost"}
    entry = replans["d1_lost"]
    assert entry["satisfied"] is True and entry["code"] is None
    sub = mockup_build / entry["folder"]
    artefacts = manifest["artefacts"]
    assert isinstance(artefacts, dict)
    for p in sub.rglob("*"):
        rel = str(p.relative_to(mockup_build))
        # every file of the replan is hashed in the build's manifest, but the views drawn
        # from them (pictures, report), which no manifest hashes
        if p.is_file() and not is_derived(str(p.relative_to(sub))):
            assert artefacts[rel] == hashlib.sha256(p.read_bytes()).hexdigest(), rel
    inner = _valid_manifest((sub / "manifest.json").read_bytes())
    record = inner["replan"]
    assert isinstance(record, dict)
    assert record["event"]["name"] == "d1_lost" and record["diff"]["reassigned"]
    assert all(f.endswith((".plan", ".waypoints")) for f in record["upload"])
    replan_json = (sub / "replan.json").read_bytes()
    inner_artefacts = inner["artefacts"]
    assert isinstance(inner_artefacts, dict)
    assert inner_artefacts["replan.json"] == hashlib.sha256(replan_json).hexdigest()


def test_quick_contingencies_with_the_flag_before_the_file(tmp_path: Path) -> None:
    r = run_cli(
        "build",
        "--contingencies",
        "--contingency-depth",
        "assign",
        str(MOCKUP),
        "-o",
        str(tmp_path),
    )
    assert r.returncode == 0, r.stderr
    folder = tmp_path / "paper_mockup"
    table = json.loads((folder / "manifest.json").read_bytes())["contingencies"]
    assert table["mode"] == "assign" and not (folder / "contingencies").exists()
    assert all(row["outcome"] == "assignment only" for row in table["rows"])
