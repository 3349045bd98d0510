"""`missionc diff` on builds that differ by one edit: it names what changed, and only that."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from review_cases import ROOT, edited, run_cli

from missionc.review import api
from missionc.review.diff import BuildDiff


def _diff(builds: dict[str, Path], old: str, new: str, **tol: float) -> BuildDiff:
    return api.diff(builds[old], builds[new], **tol)


def test_unchanged_rebuild_is_no_change_and_exit_0(pair_builds: dict[str, Path]) -> None:
    d = _diff(pair_builds, "base", "rebuild")
    assert not d.changed
    assert d.artefacts.files == ()
    r = run_cli("diff", str(pair_builds["base"]), str(pair_builds["rebuild"]))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "no changes" in r.stdout


def test_comment_only_edit_is_no_change(pair_builds: dict[str, Path]) -> None:
    d = _diff(pair_builds, "base", "comment")
    assert not d.changed
    (manifest,) = [f for f in d.artefacts.files if f.path == "manifest.json"]
    assert [field for field, _a, _b in manifest.fields] == ["mission.source_sha256"]


def test_target_moved_5_m(pair_builds: dict[str, Path]) -> None:
    d = _diff(pair_builds, "base", "moved")
    assert d.changed
    # the same drones install the same targets in the same sorties, at the same times
    assert d.plan.moved == () and d.plan.added_sorties == () and d.plan.removed_sorties == ()
    assert d.plan.distance_changed and d.plan.total_distance[1] > d.plan.total_distance[0]
    assert d.flights.installs == ()
    by_drone = {f.drone: f for f in d.flights.drones}
    # the drone that installs c goes 5 m further north, while it holds c
    owner = next(dr for dr, _k, v in _plan_visits(pair_builds["base"]) if v == "c")
    flight = by_drone[owner]
    assert flight.max_distance is not None and 4.8 < flight.max_distance < 5.2
    start, end = next((s, e) for _d, _k, v, s, e in _visit_times(pair_builds["base"]) if v == "c")
    assert flight.at_time is not None and start - 1.0 <= flight.at_time <= end + 1.0
    changed = {f.path for f in d.artefacts.files if f.meaningful}
    assert f"{owner}/sortie-0.waypoints" in changed
    assert not d.sub_builds


def _plan_visits(folder: Path) -> list[tuple[str, int, str]]:
    doc = json.loads((folder / "manifest.json").read_text())
    return [
        (drone, s["index"], t)
        for drone, dp in doc["plan"]["drones"].items()
        for s in dp["sorties"]
        for t in s["targets"]
    ]


def _visit_times(folder: Path) -> list[tuple[str, int, str, float, float]]:
    doc = json.loads((folder / "manifest.json").read_text())
    return [
        (drone, s["index"], v["target"], v["start"], v["end"])
        for drone, dp in doc["plan"]["drones"].items()
        for s in dp["sorties"]
        for v in s["visits"]
    ]


def test_capacity_changed(pair_builds: dict[str, Path]) -> None:
    d = _diff(pair_builds, "base", "capacity")
    assert d.changed
    new = _plan_visits(pair_builds["capacity"])
    per_sortie: dict[tuple[str, int], int] = {}
    for drone, k, _t in new:
        per_sortie[drone, k] = per_sortie.get((drone, k), 0) + 1
    assert all(n <= 1 for (drone, _k), n in per_sortie.items() if drone == "d2")
    old = {t: (dr, k) for dr, k, t in _plan_visits(pair_builds["base"])}
    now = {t: (dr, k) for dr, k, t in new}
    expected = {t for t in old if old[t] != now[t]}
    assert expected, "the edit must move a target (d2 carried two)"
    assert {m.target for m in d.plan.moved} == expected
    for m in d.plan.moved:
        assert m.old == f"{old[m.target][0]}#{old[m.target][1]}"
        assert m.new == f"{now[m.target][0]}#{now[m.target][1]}"


def test_separation_raised_flags_the_clause(pair_builds: dict[str, Path]) -> None:
    d = _diff(pair_builds, "base", "separation")
    assert d.changed
    assert not d.plan.changed  # the assignment does not see the separation
    names = {c.name for c in d.verdict.clauses}
    assert names == {"dis[d1,d2]"}
    (clause,) = d.verdict.clauses
    assert clause.worse and not clause.violated
    assert clause.old is not None and clause.new is not None
    assert clause.new < clause.old - 0.5
    r = run_cli("diff", str(pair_builds["base"]), str(pair_builds["separation"]))
    assert r.returncode == 1, r.stdout + r.stderr
    assert "dis[d1,d2]" in r.stdout and "[worse]" in r.stdout


def test_tolerances_hide_noise(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    noisy = tmp_path / "pair"
    shutil.copytree(pair_builds["base"], noisy)
    manifest = json.loads((noisy / "manifest.json").read_text())
    clause = manifest["verification"]["clauses"]["dis[d1,d2]"]
    clause["robustness"] += 0.004
    (noisy / "manifest.json").write_text(json.dumps(manifest, indent=2))
    wpl = noisy / "d1" / "sortie-0.waypoints"
    rows = wpl.read_text().splitlines()
    fields = rows[2].split("\t")
    fields[10] = f"{float(fields[10]) + 0.004:.3f}"  # 4 mm higher
    rows[2] = "\t".join(fields)
    wpl.write_text("\n".join(rows) + "\n")
    d = api.diff(pair_builds["base"], noisy)
    assert not d.changed
    assert {f.path for f in d.artefacts.files} == {"manifest.json", "d1/sortie-0.waypoints"}
    strict = api.diff(pair_builds["base"], noisy, position_tolerance=0.001)
    assert strict.changed
    assert [c.name for c in strict.verdict.clauses] == ["dis[d1,d2]"]
    (fd,) = [f for f in strict.artefacts.files if f.meaningful]
    assert fd.path == "d1/sortie-0.waypoints" and len(fd.items) == 1
    r = run_cli("diff", "--position-tolerance", "0.001", str(pair_builds["base"]), str(noisy))
    assert r.returncode == 1 and "d1/sortie-0.waypoints: 1 item(s)" in r.stdout, r.stdout


def test_formats(pair_builds: dict[str, Path]) -> None:
    base, new = str(pair_builds["base"]), str(pair_builds["capacity"])
    r = run_cli("diff", "--format", "json", base, new)
    assert r.returncode == 1, r.stderr
    doc = json.loads(r.stdout)
    assert doc["changed"] is True and doc["plan"]["changed"] is True
    assert {m["target"] for m in doc["plan"]["moved"]}
    r = run_cli("diff", "--format", "markdown", base, new)
    assert r.returncode == 1, r.stderr
    assert "### Plan" in r.stdout and "| seq | old | new |" in r.stdout


def test_not_a_build_is_exit_2(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    r = run_cli("diff", str(tmp_path), str(pair_builds["base"]))
    assert r.returncode == 2
    assert "MC607" in r.stderr and "Traceback" not in r.stderr


def test_plot_draws_old_and_new(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    api.diff(pair_builds["base"], pair_builds["moved"], plot_dir=tmp_path / "plot")
    names = sorted(p.name for p in (tmp_path / "plot").iterdir())
    assert names == ["profile.svg", "timeline.svg", "top.svg"]
    for name in names:
        text = (tmp_path / "plot" / name).read_text()
        assert "d1 (old)" in text and "d1 (new)" in text


def test_build_check_says_what_changed(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    out = tmp_path / "out"
    shutil.copytree(pair_builds["base"], out / "pair")
    src = edited(tmp_path, "separation")
    r = run_cli("build", "--check", str(src), "-o", str(out), cwd=ROOT)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "changed  d2/sortie-0.waypoints" in r.stdout
    assert "what changed" in r.stdout and "dis[d1,d2]" in r.stdout and "[worse]" in r.stdout
