"""Chained replans: a replanned build folder replanned again after a later event.

Reading a replanned folder gives back exactly what `replan` made (its mission derived from
the parent and the event, its plan and trajectory); the drones lost earlier take no new work,
closed stations and landing sites stay closed; a second failure either verifies with every
target installed exactly once across the chain, or fails with MC601 for the targets it
leaves; events out of order are MC602, a tampered replanned folder is MC606."""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from missionc import api
from missionc.diagnostics import MissionError
from missionc.ir.events import (
    DroneDelay,
    DroneFailure,
    Event,
    FailureMode,
    InstallFailure,
    StationClosed,
)
from missionc.ir.events.record import event_record
from missionc.replan import parse_event, replan
from missionc.replan.build_folder import BuildInputs, event_from_json, read_build
from missionc.statefiles.write import STATE_PLAN, STATE_TRAJECTORY, exact_json

ROOT = Path(__file__).resolve().parents[2]
MOCKUP = ROOT / "fixtures" / "paper_mockup.yaml"


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The mock-up built once (with the replan of its mission-file event d1_lost)."""
    return api.build(MOCKUP, tmp_path_factory.mktemp("chain")).folder


@pytest.fixture(scope="module")
def d1_at_50(base: Path) -> Path:
    """The build replanned after `d1 fails at 50` (the reserve d3 takes over)."""
    [(folder, _)] = api.replan(base, ["d1 fails at 50"])
    return folder


def _code(exc: pytest.ExceptionInfo[MissionError]) -> str:
    return exc.value.diagnostics[0].code


def _same_as_replan(parent: Path, text: str, folder: Path) -> BuildInputs:
    """The folder read back is exactly the build `replan` makes from its parent."""
    p = read_build(parent)
    r = replan(
        p.mission,
        p.plan,
        p.trajectory,
        parse_event(text, p.mission),
        unavailable=p.lost,
        closed=p.closed,
    )
    b = read_build(folder)
    assert (b.mission, b.plan, b.trajectory) == (r.mission, r.plan, r.trajectory)
    assert b.lost == r.lost and b.time == r.time
    assert [e.name for e in b.events] == [*(e.name for e in p.events), r.event.name]
    return b


def _targets(b: BuildInputs) -> set[str]:
    return {q.name for q in b.mission.targets}


def _check_chain(folder: Path) -> None:
    """Across the chain of replans ending in `folder` (a verified build), no target is lost
    and none installed twice: the targets installed at each event only grow, and with the
    ones installed after the last event they are every target, each once."""
    b = read_build(folder)
    assert b.events
    chain = [folder]
    while len(chain) < len(b.events):
        chain.insert(0, chain[0].parent.parent)
    before: set[str] = set()
    for f in chain:
        doc = json.loads((f / "replan.json").read_text())
        now = {q for s in doc["state"] for q in s["installed"]}
        assert before <= now
        before = now
    t = b.time
    assert t is not None
    after = [v.target for _, _, v in b.plan.visits() if v.end > t]
    assert len(after) == len(set(after))
    assert not before & set(after)
    assert before | set(after) == _targets(b)
    assert sorted(v.target for _, _, v in b.plan.visits()) == sorted(_targets(b))


def _check_second_failure(parent: Path, text: str) -> None:
    """`text` (a drone failure) after the replan in `parent`: either a verified chain, or
    MC601 whose counts are those of the failed drone's targets not yet installed."""
    b = read_build(parent)
    event = parse_event(text, b.mission)
    pending = [
        v.target
        for p in b.plan.drones
        if p.drone == event.drone
        for s in p.sorties
        for v in s.visits
        if v.end > event.time
    ]
    assert pending
    try:
        [(folder, summary)] = api.replan(parent, [text])
    except MissionError as exc:
        [d] = exc.diagnostics
        assert d.code == "MC601"
        m = re.search(r"(\d+) of (\d+) left-over targets remain", d.message)
        assert m is not None, d.message
        [remain] = [n for n in d.notes if n.startswith("targets that remain: ")]
        left = remain.removeprefix("targets that remain: ").split(", ")
        [placed] = [n for n in d.notes if n.startswith("best partial plan: ")]
        k = int(placed.split()[3])
        # every pending target of the failed drone is left over (a wide replan pools more);
        # the ones that remain are not installed yet, and placed + remaining = left over
        assert int(m.group(1)) == len(left) >= 1
        assert int(m.group(2)) >= len(pending) and k + len(left) == int(m.group(2))
        not_installed = {v.target for _, _, v in b.plan.visits() if v.end > event.time}
        assert set(left) <= not_installed
        [avail] = [n for n in d.notes if n.startswith("drones available: ")]
        assert not any(f"{x} (" in avail for x in (*b.lost, event.drone))
        return
    assert "verified" in summary and "NOT verified" not in summary
    assert folder == parent / "replan" / event.name
    after = read_build(folder)
    assert set(after.lost) == {*b.lost, event.drone}
    for lost in b.lost:  # a drone lost earlier took no new work
        assert after.plan.drone_plan(lost).sorties == b.plan.drone_plan(lost).sorties
    _check_chain(folder)


def test_a_replanned_folder_reads_back_exactly_what_replan_made(base: Path, d1_at_50: Path) -> None:
    b = _same_as_replan(base, "d1 fails at 50", d1_at_50)
    assert b.lost == ("d1",) and b.time == 50.0
    # the replan `missionc build` made for the mission file's event reads back too
    d1_lost = read_build(base / "replan" / "d1_lost")
    assert [e.name for e in d1_lost.events] == ["d1_lost"] and d1_lost.lost == ("d1",)


@pytest.mark.parametrize("second", ["d2 fails at 52", "d3 fails at 80"])
def test_a_second_failure_verifies_or_says_how_many_targets_remain(
    d1_at_50: Path, second: str
) -> None:
    _check_second_failure(d1_at_50, second)


def test_three_events_chain(base: Path) -> None:
    [(f1, _)] = api.replan(base, ["drone_delay d2 10 3"])
    [(f2, _)] = api.replan(f1, ["d2 fails at 60"])
    [(f3, summary)] = api.replan(f2, ["drone_delay d3 65 2"])
    assert f3 == base / "replan/drone_delay-d2-10s-by3s/replan/drone_failure-d2-60s/replan" / (
        "drone_delay-d3-65s-by2s"
    )
    assert "after: drone_delay-d2-10s-by3s, drone_failure-d2-60s (lost: d2)" in summary
    b = _same_as_replan(f2, "drone_delay d3 65 2", f3)
    assert b.lost == ("d2",) and [e.kind for e in b.events] == [
        "drone_delay",
        "drone_failure",
        "drone_delay",
    ]
    _check_chain(f3)


def test_a_land_here_failure_then_another_event(base: Path) -> None:
    [(f1, _)] = api.replan(base, ["d1 fails at 40 land_here"])
    b = _same_as_replan(base, "d1 fails at 40 land_here", f1)
    assert "d1_landed" in {s.name for s in b.mission.stations}
    assert b.mission.drone("d1").home == "d1_landed" and b.closed == ("d1_landed",)
    [(f2, _)] = api.replan(f1, ["drone_delay d2 55 3"])
    after = read_build(f2)
    assert after.closed == ("d1_landed",)
    uses = {
        (p.drone, st)
        for p in after.plan.drones
        for s in p.sorties
        for st in (s.start_station, s.end_station)
    }
    assert {d for d, st in uses if st == "d1_landed"} == {"d1"}
    _check_chain(f2)


def test_an_event_before_the_last_one_is_mc602(d1_at_50: Path) -> None:
    with pytest.raises(MissionError) as err:
        api.replan(d1_at_50, ["d2 fails at 30"])
    assert _code(err) == "MC602"
    d = err.value.diagnostics[0]
    assert "before event `drone_failure-d1-50s` at 50 s" in d.message
    assert d.hint and "at or after 50 s" in d.hint
    with pytest.raises(MissionError) as err:
        api.replan(d1_at_50, ["drone_delay d1 60 5"])
    assert _code(err) == "MC602" and "was lost" in err.value.diagnostics[0].message
    assert not (d1_at_50 / "replan").exists()


def _rehash(folder: Path, rel: str, data: object) -> None:
    """Write state file `rel` and record its new SHA-256 in the manifest (a consistent edit)."""
    raw = exact_json(data)
    (folder / rel).write_bytes(raw)
    manifest = json.loads((folder / "manifest.json").read_text())
    manifest["artefacts"][rel] = hashlib.sha256(raw).hexdigest()
    (folder / "manifest.json").write_text(json.dumps(manifest))


def test_a_tampered_replanned_folder_is_mc606(base: Path, d1_at_50: Path, tmp_path: Path) -> None:
    copy = tmp_path / base.name
    shutil.copytree(base, copy)
    folder = copy / d1_at_50.relative_to(base)
    plan = json.loads((folder / STATE_PLAN).read_text())
    traj = json.loads((folder / STATE_TRAJECTORY).read_text())
    manifest = (folder / "manifest.json").read_bytes()
    traj_raw = (folder / STATE_TRAJECTORY).read_bytes()

    def fails(*words: str) -> None:
        with pytest.raises(MissionError) as err:
            api.replan(folder, ["d3 fails at 80"])
        assert _code(err) == "MC606"
        message = err.value.diagnostics[0].message
        assert all(w in message for w in words), message

    edited = json.loads(json.dumps(plan))
    edited["drones"][2]["sorties"][0]["land"] += 1.0
    (folder / STATE_PLAN).write_bytes(exact_json(edited))
    fails("changed since the build")
    # consistent edits (the manifest's SHA-256 updated too) are caught by their meaning
    edited = json.loads(json.dumps(plan))
    edited["drones"][2]["sorties"][0]["end_station"] = "rs9"
    _rehash(folder, STATE_PLAN, edited)
    fails("unknown station `rs9`")
    _rehash(folder, STATE_PLAN, plan)
    d3 = next(d for d in traj["drones"] if d["drone"] == "d3")
    d3["positions"][80] = [0.0, 0.0, 5.0]  # into the tower
    _rehash(folder, STATE_TRAJECTORY, traj)
    fails("does not match the replan of its parent", "not verified")
    (folder / "manifest.json").write_bytes(manifest)
    (folder / STATE_TRAJECTORY).write_bytes(traj_raw)
    read_build(folder)  # as written, it reads
    event = json.loads(manifest)
    event["replan"]["event"]["time_s"] = 45.0
    (folder / "manifest.json").write_text(json.dumps(event))
    fails("manifest records 50.0 s")
    # a replanned folder taken out of the build it replans
    (folder / "manifest.json").write_bytes(manifest)
    alone = tmp_path / "alone"
    shutil.copytree(folder, alone)
    with pytest.raises(MissionError) as err:
        read_build(alone)
    assert _code(err) == "MC606" and "not inside the build folder" in str(err.value)


def _run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "missionc.cli", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env={"CI": "true", "PATH": "/usr/bin:/bin"},
        timeout=600,
    )


def test_a_chain_on_the_command_line(base: Path, tmp_path: Path) -> None:
    copy = tmp_path / base.name
    shutil.copytree(base, copy, ignore=shutil.ignore_patterns("replan"))
    r = _run_cli("replan", str(copy), "--event", "d1 fails at 50")
    assert r.returncode == 0, r.stderr
    first = copy / "replan" / "drone_failure-d1-50s"
    for second, name in (
        ("drone_delay d2 55 3", "drone_delay-d2-55s-by3s"),
        ("d3 fails at 80", "drone_failure-d3-80s"),
    ):
        r = _run_cli("replan", str(first), "--event", second)
        assert r.returncode in (0, 1), r.stderr
        assert "Traceback" not in r.stderr + r.stdout
        nested = first / "replan" / name
        if r.returncode == 0:
            assert f"artefacts in {nested}/" in r.stdout
            assert (nested / "manifest.json").is_file() and (nested / "replan.json").is_file()
            doc = json.loads((nested / "replan.json").read_text())
            assert doc["event"]["name"] == name and doc["verdict"]["satisfied"]
        else:
            assert re.search(r"error\[MC60\d\]", r.stderr), r.stderr
            assert not nested.exists()
    assert (first / "replan" / "drone_delay-d2-55s-by3s").is_dir()  # a delay of 3 s is absorbed


@pytest.mark.parametrize(
    "event",
    [
        DroneFailure("a", 48.0, "d1", FailureMode.LAND_HERE),
        InstallFailure("b", "s01_sw_03"),
        InstallFailure("b2", "s01_sw_03", 70.0),
        StationClosed("c", 60.0, "rs2"),
        DroneDelay("d", 30.0, "d2", 10.0),
    ],
)
def test_an_event_reads_back_from_its_json(event: Event) -> None:
    assert event_from_json(json.loads(json.dumps(event_record(event)))) == event


def test_a_malformed_recorded_event_is_mc606() -> None:
    good = event_record(DroneFailure("a", 48.0, "d1"))
    no_drone = {k: v for k, v in good.items() if k != "drone"}
    for bad in (
        None,
        {**good, "kind": "meteor"},
        {**good, "kind": ["drone_failure"]},
        {**good, "time_s": "48"},
        {**good, "time_s": True},
        {**good, "drone": 3},
        {**good, "mode": "explode"},
        {**good, "name": None},
        no_drone,
        {"name": "a"},
    ):
        with pytest.raises(MissionError) as err:
            event_from_json(bad)
        assert _code(err) == "MC606"
