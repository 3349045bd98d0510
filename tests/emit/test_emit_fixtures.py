"""Emission on the project's fixtures, loaded by the real loader, with hand-made plans.

Each drone of a hand plan climbs vertically from its pad to the height of its targets, flies
to each target's centre at 1 m/s, holds T_ins, returns above its pad and lands; drones without
a plan stay on their pads. The trajectories are eased polylines (still at every key point)."""

from __future__ import annotations

import io
import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from pymavlink import mavwp

from missionc.check.mission_file import load_mission
from missionc.emit import emit_artefacts
from missionc.emit.autopilot import build_sorties, sample_fleet
from missionc.ir.mission import Mission
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.ir.verdict import ClauseResult, Verdict

ROOT = Path(__file__).resolve().parents[2]
Key = tuple[float, tuple[float, float, float]]


def _dist(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    return math.dist(a, b)


def _sortie(
    mission: Mission, drone: str, targets: list[str], takeoff: float
) -> tuple[Sortie, list[Key]]:
    d = mission.drone(drone)
    pad = d.pad
    centres = [mission.target(t).box.center for t in targets]
    z = max(c[2] for c in centres)
    t = takeoff
    keys: list[Key] = [(t, pad)]
    t += math.ceil(max(4.0, z - pad[2]))
    here = (pad[0], pad[1], z)
    keys.append((t, here))
    visits = []
    for name, c in zip(targets, centres, strict=True):
        t += math.ceil(max(3.0, _dist(here, c)))
        keys.append((t, c))
        start = t
        t += math.ceil(mission.timing.t_install)
        keys.append((t, c))
        visits.append(Visit(name, start, t))
        here = c
    above = (pad[0], pad[1], z)
    t += math.ceil(max(3.0, _dist(here, above)))
    keys.append((t, above))
    t += math.ceil(max(4.0, z - pad[2]))
    keys.append((t, pad))
    length = sum(_dist(a[1], b[1]) for a, b in itertools.pairwise(keys))
    refill = t + math.ceil(mission.timing.t_refill)
    sortie = Sortie(drone, 0, d.start, d.start, takeoff, t, refill, tuple(visits), length)
    return sortie, keys


def _eased(name: str, keys: list[Key], n: int) -> DroneTrajectory:
    pos, vel = [], []
    for k in range(n + 1):
        t = float(k)
        if t <= keys[0][0] or t >= keys[-1][0]:
            p = keys[0][1] if t <= keys[0][0] else keys[-1][1]
            pos.append(p)
            vel.append((0.0, 0.0, 0.0))
            continue
        i = max(j for j in range(len(keys) - 1) if keys[j][0] <= t)
        (t0, a), (t1, b) = keys[i], keys[i + 1]
        s = (t - t0) / (t1 - t0)
        f = (1 - math.cos(math.pi * s)) / 2
        df = math.pi / (2 * (t1 - t0)) * math.sin(math.pi * s)
        pos.append(tuple(ai + (bi - ai) * f for ai, bi in zip(a, b, strict=True)))
        vel.append(tuple((bi - ai) * df for ai, bi in zip(a, b, strict=True)))
    return DroneTrajectory(name, tuple(pos), tuple(vel))  # type: ignore[arg-type]


def _hand_build(mission: Mission, work: dict[str, list[str]]) -> tuple[Plan, Trajectory, Verdict]:
    n = int(mission.timing.horizon / mission.timing.period)
    dps, trajs = [], []
    for d in mission.drones:
        if d.name in work:
            sortie, keys = _sortie(mission, d.name, work[d.name], 0.0)
            assert sortie.land <= mission.timing.horizon
            dps.append(DronePlan(d.name, d.start, d.start, (sortie,)))
        else:
            keys = [(0.0, d.pad)]
        trajs.append(_eased(d.name, keys, n))
    plan = Plan(
        mission.name,
        mission.objective.kind,
        0.0,
        0.0,
        0.0,
        SolveStatus.OPTIMAL,
        tuple(dps),
        sum(p.length for p in dps),
        max(p.finish for p in dps),
    )
    traj = Trajectory(mission.name, mission.timing.period, tuple(trajs), "epigraph")
    verdict = Verdict(
        True,
        0.1,
        mission.safety.epsilon,
        mission.timing.sample_period,
        (ClauseResult("ws", 0.1, 0.0, None),),
        (),
    )
    return plan, traj, verdict


@pytest.mark.parametrize(
    ("fixture", "work"),
    [
        ("paper_mockup.yaml", {"d1": ["s01_sw_01", "s01_sw_02"], "d2": ["s01_sw_07", "s01_sw_08"]}),
        ("line_1span.yaml", {"d1": ["s01_sw_07", "s01_sw_08"], "d3": ["s01_sw_20", "s01_sw_21"]}),
    ],
)
def test_fixture_builds_emit_loadable_files(
    tmp_path: Path, fixture: str, work: dict[str, list[str]]
) -> None:
    mission = load_mission(ROOT / "fixtures" / fixture)
    plan, traj, verdict = _hand_build(mission, work)
    out = emit_artefacts(mission, plan, traj, verdict, tool_version="0.1.0")
    builds, diags = build_sorties(mission, plan, sample_fleet(mission, traj))
    assert diags == []
    home_row = 1  # every QGC WPL 110 file starts with the home row
    for drone in work:
        data = out[f"{drone}/sortie-0.waypoints"]
        f = tmp_path / f"{drone}.waypoints"
        f.write_bytes(data)
        loader = mavwp.MAVWPLoader()
        assert loader.load(str(f)) == len(builds[(drone, 0)].mission.items) + home_row
        doc = json.loads(out[f"{drone}/sortie-0.plan"])
        assert len(doc["mission"]["items"]) == len(builds[(drone, 0)].mission.items)
        assert builds[(drone, 0)].max_deviation <= mission.export.path_tolerance + 0.02
    for d in mission.drones:
        assert f"{d.name}/trajectory.csv" in out
    manifest = json.loads(out["manifest.json"])
    assert manifest["mission"]["source_sha256"] == mission.source_sha256
    reader = make_reader(io.BytesIO(out["trajectory.mcap"]), validate_crcs=True)
    topics = {c.topic for c in reader.get_summary().channels.values()}  # type: ignore[union-attr]
    assert {f"/drones/{d.name}/pose" for d in mission.drones} <= topics
    scene = next(m for _s, _c, m in reader.iter_messages(topics=["/scene"]))
    ids = {e["id"] for e in json.loads(scene.data)["entities"]}
    assert {f"obstacle/{o.name}" for o in mission.obstacles} <= ids
    assert {f"wire/{w.name}" for w in mission.powerline.wires} <= ids  # type: ignore[union-attr]
    first = next(iter(work))
    rows = [r.split("\t") for r in out[f"{first}/sortie-0.waypoints"].decode().split("\n")[1:-1]]
    lat = np.array([float(r[8]) for r in rows if r[3] == "16"])
    assert np.all(np.abs(lat - mission.origin.lat) < 0.01)
