"""Ordinary lines build: slopes, bends, two shield wires, rising ground (issue 17's lines).

Test data (tests/geometry/data/):
- `sloped_span.yaml`: one span over ground 20 m apart in altitude, whose old wire boxes cut
  into a hold box (the old model could not build it);
- `bent_two_wire.yaml`: towers 35, 42 and 38 m, a 30° bend at the tallest, two shield
  wires 6 m apart;
- `rising_ground.yaml`: three spans, tower bases 0–20 m above the origin, two 30° bends,
  stations on their own ground, altitudes exported AMSL; `rising_ground_d1.plan.json` a plan
  of its drone d1 that crosses the bend tower and the line.
Each build is verified by the exact verifier and its autopilot paths are re-checked (a
failure there is MC501 and no build). The rising_ground tests are whole builds of a minute
or more and run with MISSIONC_SLOW=1 (marked `slow`); the default run builds the other two.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Callable
from pathlib import Path

import pytest
from mcap.reader import make_reader

from missionc import api
from missionc.check.mission_file import load_mission
from missionc.emit.autopilot import build_sorties, sample_fleet
from missionc.ir.dump import to_data
from missionc.ir.mission import AltitudeMode, Mission, ObstacleKind
from missionc.statefiles.read import plan_from_data, trajectory_from_data
from missionc.trajectory import optimise
from missionc.vehicle.mavlink import Frame
from missionc.verify import require_verified

DATA = Path(__file__).resolve().parent / "data"


SLOW = pytest.mark.skipif(
    not os.environ.get("MISSIONC_SLOW"),
    reason="rising_ground's build takes a minute or more (MISSIONC_SLOW=1)",
)
"""The whole builds beyond the first two lines (about half a minute of CPU each) run only on
request, so the default run keeps about a minute of them."""


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], api.BuildResult]:
    """Build a line of tests/geometry/data once per module, when a test first asks for it."""
    out = tmp_path_factory.mktemp("lines")
    cache: dict[str, api.BuildResult] = {}

    def get(name: str) -> api.BuildResult:
        if name not in cache:
            cache[name] = api.build(DATA / f"{name}.yaml", out, events=False)
        return cache[name]

    return get


@pytest.mark.parametrize(
    "name",
    [
        "sloped_span",
        "bent_two_wire",
        pytest.param("rising_ground", marks=[pytest.mark.slow, SLOW]),
    ],
)
def test_line_builds_and_verifies(built: Callable[[str], api.BuildResult], name: str) -> None:
    result = built(name)
    v = result.verdict
    assert v is not None and v.satisfied, [d.message for d in v.diagnostics] if v else None
    assert v.robustness >= v.epsilon
    manifest = json.loads((result.folder / "manifest.json").read_bytes())
    assert manifest["verification"]["satisfied"] is True
    # every sortie was written: its autopilot path passed the re-check
    sorties = [s for d in manifest["plan"]["drones"].values() for s in d["sorties"]]
    assert sorties and all((result.folder / s["files"]["waypoints"]).exists() for s in sorties)


def test_conductors_are_obstacles_in_the_ir_the_scene_and_the_verdict(
    built: Callable[[str], api.BuildResult],
) -> None:
    result = built("bent_two_wire")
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


@pytest.mark.slow
@SLOW
def test_leg_over_the_bend_tower_and_back_across_the_line() -> None:
    m = load_mission(DATA / "rising_ground.yaml")
    data = json.loads((DATA / "rising_ground_d1.plan.json").read_bytes())
    keep = {v["target"] for d in data["drones"] for s in d["sorties"] for v in s["visits"]}
    sub = dataclasses.replace(m, targets=tuple(t for t in m.targets if t.name in keep))
    plan = plan_from_data(data, sub)
    v = require_verified(sub, plan, optimise(sub, plan))
    assert v.satisfied and v.robustness >= sub.safety.epsilon


@pytest.mark.parametrize(
    ("name", "grounds"),
    [("sloped_span", 1), pytest.param("rising_ground", 3, marks=[pytest.mark.slow, SLOW])],
)
def test_altitudes_over_rising_ground_in_both_modes(
    built: Callable[[str], api.BuildResult], name: str, grounds: int
) -> None:
    """Every sortie's home is where its drone arms (its station's ground), and the two
    altitude modes differ by exactly that home's altitude above mean sea level."""
    result = built(name)
    mission = load_mission(DATA / f"{name}.yaml")
    state = result.folder / "state"
    plan = plan_from_data(json.loads((state / "plan.json").read_bytes()), mission)
    traj = trajectory_from_data(json.loads((state / "trajectory.json").read_bytes()), mission)
    fleet = sample_fleet(mission, traj)

    def in_mode(mode: AltitudeMode) -> Mission:
        return dataclasses.replace(
            mission, export=dataclasses.replace(mission.export, altitude_mode=mode)
        )

    amsl_builds, _ = build_sorties(in_mode(AltitudeMode.AMSL), plan, fleet)
    rel_builds, _ = build_sorties(in_mode(AltitudeMode.RELATIVE), plan, fleet)
    homes = set()
    for key, b in amsl_builds.items():
        sm_a, sm_r = b.mission, rel_builds[key].mission
        start = sm_a.flown.nodes[0].position  # where the drone arms: its home
        homes.add(round(start[2], 3))
        assert sm_a.home_alt_amsl == pytest.approx(mission.origin.alt + start[2], abs=1e-3)
        for ia, ir_ in zip(sm_a.items, sm_r.items, strict=True):
            assert ia.command == ir_.command
            if ia.frame == int(Frame.GLOBAL) and ia.lat_e7:
                assert ir_.frame == int(Frame.GLOBAL_RELATIVE_ALT)
                # AMSL = origin's level + u; relative = u − the home's u
                assert ia.alt - ir_.alt == pytest.approx(sm_a.home_alt_amsl, abs=2e-3)
    # the sorties start from stations on their own ground, none at the origin's level
    assert len(homes) >= grounds and min(homes) > 1.0
