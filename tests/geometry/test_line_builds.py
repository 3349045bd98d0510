"""Ordinary lines build: slopes, bends, two shield wires, rising ground (issue 17's lines).

Test data (tests/geometry/data/):
- `sloped_span.yaml`: one span over ground 20 m apart in altitude, whose old wire boxes cut
  into a hold box (the old model could not build it);
- `bent_two_wire.yaml`: towers 35, 42 and 38 m, a 30° bend at the tallest, two shield
  wires 6 m apart;
- `rising_ground.yaml`: three spans, tower bases 0–20 m above the origin, two 30° bends,
  stations on their own ground, altitudes exported AMSL.
Each build is verified by the exact verifier and its autopilot paths are re-checked (a
failure there is MC501 and no build).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from missionc import api
from missionc.check.mission_file import load_mission
from missionc.emit.autopilot import build_sorties, sample_fleet
from missionc.ir.dump import to_data
from missionc.ir.mission import AltitudeMode, Mission, ObstacleKind
from missionc.statefiles.read import plan_from_data, trajectory_from_data
from missionc.vehicle.mavlink import Frame

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict[str, api.BuildResult]:
    out = tmp_path_factory.mktemp("lines")
    return {
        name: api.build(DATA / f"{name}.yaml", out, events=False)
        for name in ("sloped_span", "bent_two_wire", "rising_ground")
    }


@pytest.mark.parametrize("name", ["sloped_span", "bent_two_wire", "rising_ground"])
def test_line_builds_and_verifies(built: dict[str, api.BuildResult], name: str) -> None:
    result = built[name]
    v = result.verdict
    assert v is not None and v.satisfied, [d.message for d in v.diagnostics] if v else None
    assert v.robustness >= v.epsilon
    manifest = json.loads((result.folder / "manifest.json").read_bytes())
    assert manifest["verification"]["satisfied"] is True
    # every sortie was written: its autopilot path passed the re-check
    sorties = [s for d in manifest["plan"]["drones"].values() for s in d["sorties"]]
    assert sorties and all((result.folder / s["files"]["waypoints"]).exists() for s in sorties)


def test_conductors_are_obstacles_in_the_ir_the_scene_and_the_verdict(
    built: dict[str, api.BuildResult],
) -> None:
    result = built["bent_two_wire"]
    mission = load_mission(DATA / "bent_two_wire.yaml")
    ir = to_data(mission)
    kinds = {o["kind"] for o in ir["obstacles"]}
    assert {"conductor", "crossarm", "wire", "tower"} <= kinds
    conductor = next(o for o in ir["obstacles"] if o["kind"] == "conductor")
    assert conductor["shape"]["axes"] and conductor["name"].startswith("s01_L")
    # the MCAP scene: one turned cube per conductor piece, the conductors drawn as wires
    with (result.folder / "trajectory.mcap").open("rb") as f:
        scene = next(
            json.loads(m.data) for _s, _c, m in make_reader(f).iter_messages(topics=["/scene"])
        )
    ents = {e["id"]: e for e in scene["entities"]}
    pieces = [o.name for o in mission.obstacles if o.kind is ObstacleKind.CONDUCTOR]
    for name in pieces:
        ent = ents[f"obstacle/{name}"]
        assert ent["metadata"] == [{"key": "kind", "value": "conductor"}]
        assert ent["cubes"][0]["pose"]["orientation"]["w"] < 1.0  # turned with the span
    assert any(k.startswith("wire/s01_L") for k in ents)
    # the verdict: how close the drones came to the conductors, and to the wire
    clear = json.loads((result.folder / "manifest.json").read_bytes())["verification"]["clearances"]
    assert clear["conductor"]["obstacle"] in pieces
    assert clear["conductor"]["margin"] > mission.safety.epsilon
    assert clear["wire"]["margin"] < clear["conductor"]["margin"]


def _mission_of(result: api.BuildResult) -> Mission:
    return load_mission(DATA / f"{result.folder.name}.yaml")


def test_altitudes_over_rising_ground_in_both_modes(built: dict[str, api.BuildResult]) -> None:
    result = built["rising_ground"]
    mission = _mission_of(result)
    assert mission.export.altitude_mode is AltitudeMode.AMSL
    state = result.folder / "state"
    plan = plan_from_data(json.loads((state / "plan.json").read_bytes()), mission)
    traj = trajectory_from_data(json.loads((state / "trajectory.json").read_bytes()), mission)
    fleet = sample_fleet(mission, traj)
    relative = dataclasses.replace(
        mission, export=dataclasses.replace(mission.export, altitude_mode=AltitudeMode.RELATIVE)
    )
    amsl_builds, _ = build_sorties(mission, plan, fleet)
    rel_builds, _ = build_sorties(relative, plan, fleet)
    grounds = set()
    for key, b in amsl_builds.items():
        sm_a, sm_r = b.mission, rel_builds[key].mission
        start = sm_a.flown.nodes[0].position  # where the drone arms: its home
        grounds.add(round(start[2], 3))
        assert sm_a.home_alt_amsl == pytest.approx(mission.origin.alt + start[2], abs=1e-3)
        for ia, ir_ in zip(sm_a.items, sm_r.items, strict=True):
            assert ia.command == ir_.command
            if ia.frame == int(Frame.GLOBAL) and ia.lat_e7:
                assert ir_.frame == int(Frame.GLOBAL_RELATIVE_ALT)
                # AMSL = origin's level + u; relative = u − the home's u
                assert ia.alt - ir_.alt == pytest.approx(sm_a.home_alt_amsl, abs=2e-3)
    # the sorties start from stations on three different grounds
    assert len(grounds) >= 3
