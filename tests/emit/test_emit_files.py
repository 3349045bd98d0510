"""Mission files: pymavlink's loader, the QGroundControl layout, firmware profiles."""

from __future__ import annotations

import json
from pathlib import Path

import emit_scenario as S
import numpy as np
import pytest
from pymavlink import mavwp

from missionc.diagnostics import MissionError
from missionc.emit import emit_artefacts
from missionc.emit.autopilot import build_sorties, sample_fleet
from missionc.emit.item_check import validate_items
from missionc.emit.items import MissionItem
from missionc.emit.sortie_items import upload_items, waypoint_rows
from missionc.ir.mission import AltitudeMode, Firmware
from missionc.vehicle.firmware import ARDUPILOT, PX4
from missionc.vehicle.mavlink import Cmd, Frame


def _rows(data: bytes) -> list[list[str]]:
    lines = data.decode("ascii").split("\n")
    assert lines[0] == "QGC WPL 110" and lines[-1] == ""
    return [ln.split("\t") for ln in lines[1:-1]]


@pytest.mark.parametrize("firmware", [Firmware.ARDUPILOT, Firmware.PX4])
def test_waypoint_files_load_in_pymavlink(tmp_path: Path, firmware: Firmware) -> None:
    m, p, t, v = S.build(firmware=firmware)
    out = emit_artefacts(m, p, t, v, tool_version="0.1.0")
    fleet = sample_fleet(m, t)
    builds, diags = build_sorties(m, p, fleet)
    assert diags == []
    names = sorted(k for k in out if k.endswith(".waypoints"))
    assert names == ["d1/sortie-0.waypoints", "d1/sortie-1.waypoints", "d2/sortie-0.waypoints"]
    for name in names:
        data = out[name]
        assert b"\r" not in data
        f = tmp_path / name.replace("/", "_")
        f.write_bytes(data)
        loader = mavwp.MAVWPLoader()
        n = loader.load(str(f))
        drone, k = name.split("/")[0], int(name.split("-")[1].split(".")[0])
        expected = waypoint_rows(builds[(drone, k)].mission)
        assert n == loader.count() == len(expected)
        for i, item in enumerate(expected):
            w = loader.wp(i)
            assert (w.seq, w.command, w.frame) == (i, item.command, item.frame)
            if item.has_position:
                assert round(w.x * 1e7) == item.lat_e7 and round(w.y * 1e7) == item.lon_e7
                assert w.z == pytest.approx(item.alt, abs=1e-3)
        rows = _rows(data)
        assert all(len(r) == 12 for r in rows)
        assert [int(r[0]) for r in rows] == list(range(len(rows)))
        commands = [int(r[3]) for r in rows]
        # Row 0 is home for every firmware (QGroundControl reads it as the planned home).
        assert commands[0] == Cmd.NAV_WAYPOINT and int(rows[0][2]) == Frame.GLOBAL
        commands = commands[1:]
        # NAV_DELAY (if any) and NAV_TAKEOFF first, NAV_LAND last, one release per target.
        first = 1 if commands[0] == Cmd.NAV_DELAY else 0
        assert commands[first] == Cmd.NAV_TAKEOFF and commands[-1] == Cmd.NAV_LAND
        sortie = next(s for dp in p.drones for s in dp.sorties if (s.drone, s.index) == (drone, k))
        assert commands.count(Cmd.DO_GRIPPER) == len(sortie.visits)


def test_nav_delay_keeps_plan_timing() -> None:
    m, p, t, _v = S.build()
    builds, _ = build_sorties(m, p, sample_fleet(m, t))
    first = builds[("d1", 0)].mission.items[0]
    assert first.command == Cmd.NAV_DELAY and first.params[0] == pytest.approx(2.0)
    second = builds[("d1", 1)].mission.items[0]  # started when the refill ends (t = 39)
    assert second.command == Cmd.NAV_DELAY and second.params[0] == pytest.approx(1.0)
    assert builds[("d2", 0)].mission.items[0].command == Cmd.NAV_TAKEOFF  # take-off at t = 0
    m2, *_ = S.build(nav_delay=False)
    builds2, _ = build_sorties(m2, p, sample_fleet(m2, t))
    for b in builds2.values():
        assert b.mission.items[0].command == Cmd.NAV_TAKEOFF
        assert not any(it.what.startswith("wait for take-off") for it in b.mission.items)


def test_ardupilot_holds_are_whole_seconds_or_nav_delays() -> None:
    """AP_Mission keeps a waypoint hold in whole seconds: fractional waits become NAV_DELAY."""
    for fw in (Firmware.ARDUPILOT, Firmware.PX4):
        m, p, t, _v = S.build(firmware=fw)
        builds, _ = build_sorties(m, p, sample_fleet(m, t))
        fractional = 0
        for b in builds.values():
            items = b.mission.items
            for i, it in enumerate(items):
                if it.command != Cmd.NAV_WAYPOINT:
                    continue
                node_hold = it.params[0]
                if i + 1 < len(items) and items[i + 1].command == Cmd.NAV_DELAY:
                    assert fw is Firmware.ARDUPILOT and node_hold == 0.0
                    node_hold = items[i + 1].params[0]
                    fractional += 1
                if fw is Firmware.ARDUPILOT:
                    assert it.params[0] == int(it.params[0])
            speeds = [it.params[1] for it in items if it.command == Cmd.DO_CHANGE_SPEED]
            assert min(speeds) >= 0.2
        if fw is Firmware.PX4:
            assert fractional == 0


def test_holds_and_releases_at_every_target() -> None:
    m, p, t, _v = S.build()
    builds, _ = build_sorties(m, p, sample_fleet(m, t))
    for dp in p.drones:
        for s in dp.sorties:
            items = builds[(s.drone, s.index)].mission.items
            holds = [
                (i, it)
                for i, it in enumerate(items)
                if it.command == Cmd.NAV_WAYPOINT and it.params[0] > 0
            ]
            assert [it.what for _, it in holds] == [f"hold at {x.target}" for x in s.visits]
            for (i, it), visit in zip(holds, s.visits, strict=True):
                assert it.params[0] == pytest.approx(visit.end - visit.start)
                release = items[i + 1]
                assert release.command == Cmd.DO_GRIPPER and release.params[1] == 0.0
                assert it.span == m.target(visit.target).span


def test_plan_file_layout() -> None:
    m, p, t, v = S.build(firmware=Firmware.PX4, altitude_mode=AltitudeMode.AMSL)
    out = emit_artefacts(m, p, t, v, tool_version="0.1.0")
    doc = json.loads(out["d2/sortie-0.plan"])
    assert doc["fileType"] == "Plan" and doc["version"] == 1 and doc["groundStation"] == "missionc"
    fence = doc["geoFence"]
    assert (fence["version"], fence["circles"]) == (2, [])
    [polygon] = fence["polygons"]
    assert polygon["inclusion"] is True and polygon["version"] == 1
    assert len(polygon["polygon"]) == 4 and all(len(v) == 2 for v in polygon["polygon"])
    rally = doc["rallyPoints"]
    assert rally["version"] == 2 and len(rally["points"]) == len(m.stations)
    mis = doc["mission"]
    assert (mis["version"], mis["firmwareType"], mis["vehicleType"]) == (2, 12, 2)
    assert mis["cruiseSpeed"] == 1.5 and mis["hoverSpeed"] == 1.5
    home = mis["plannedHomePosition"]
    assert home[2] == pytest.approx(20.5)  # pad at z = 0.5 above the origin at 20 m AMSL
    wpl = _rows(out["d2/sortie-0.waypoints"])
    # The .waypoints file has a home row for PX4 too; the .plan keeps it as plannedHomePosition.
    assert len(mis["items"]) == len(wpl) - 1
    assert [float(wpl[0][8]), float(wpl[0][9])] == pytest.approx(home[:2], abs=1e-7)
    for seq, (item, row) in enumerate(zip(mis["items"], wpl[1:], strict=True)):
        assert item["type"] == "SimpleItem" and item["autoContinue"] is True
        assert item["doJumpId"] == seq + 1 and len(item["params"]) == 7
        assert (item["command"], item["frame"]) == (int(row[3]), int(row[2]))
        if item["frame"] == Frame.GLOBAL:
            assert item["AltitudeMode"] == 2 and item["AMSLAltAboveTerrain"] is None
            assert item["Altitude"] == pytest.approx(float(row[10]))
            assert f"{item['params'][4]:.7f}" == row[8]
        else:
            assert item["frame"] == Frame.MISSION and "Altitude" not in item
    # AMSL altitudes: the hold above t3 is at z = 11.2 → 31.2 m.
    hold = next(it for it in mis["items"] if it["command"] == 16 and it["params"][0] == 3.0)
    assert hold["params"][6] == pytest.approx(31.2, abs=0.01)


def test_px4_rejects_what_it_does_not_fly() -> None:
    bad = [
        MissionItem(int(Cmd.DO_SET_SERVO), int(Frame.MISSION), (9.0, 1500.0, 0.0, 0.0)),
        MissionItem(int(Cmd.NAV_PAYLOAD_PLACE), 3, (0, 0, 0, 0), 374100000, -60020000, 10.0),
        MissionItem(int(Cmd.NAV_WAYPOINT), int(Frame.GLOBAL_TERRAIN_ALT), (0, 0, 0, 0), 1, 1, 5.0),
        MissionItem(int(Cmd.NAV_RETURN_TO_LAUNCH), 3, (0, 0, 0, 0)),
    ]
    diags = validate_items(bad, PX4, "test")
    assert [d.code for d in diags] == ["MC502"] * 4
    assert "DO_SET_ACTUATOR" in (diags[0].hint or "")
    assert validate_items(bad, ARDUPILOT, "test") == []
    ok = [MissionItem(int(Cmd.NAV_RETURN_TO_LAUNCH), int(Frame.MISSION), (0, 0, 0, 0))]
    assert validate_items(ok, PX4, "test") == []
    nan = [MissionItem(int(Cmd.NAV_WAYPOINT), 3, (float("nan"), 0, 0, 0), 1, 1, 5.0)]
    assert [d.code for d in validate_items(nan, ARDUPILOT, "test")] == ["MC502"]


def test_generated_items_pass_both_profiles() -> None:
    for fw, profile in ((Firmware.ARDUPILOT, ARDUPILOT), (Firmware.PX4, PX4)):
        m, p, t, _v = S.build(firmware=fw)
        builds, diags = build_sorties(m, p, sample_fleet(m, t))
        assert diags == []
        for b in builds.values():
            assert validate_items(upload_items(b.mission, profile), profile, "x") == []


def test_tolerance_below_coordinate_resolution_is_mc503() -> None:
    m, p, t, v = S.build(tolerance=0.001)
    with pytest.raises(MissionError) as err:
        emit_artefacts(m, p, t, v, tool_version="0.1.0")
    assert [d.code for d in err.value.diagnostics] == ["MC503"]


def test_too_many_items_for_the_firmware_is_mc503() -> None:
    many = [MissionItem(int(Cmd.NAV_WAYPOINT), 3, (0, 0, 0, 0), 1, 1, 5.0)] * 701  # with home
    assert [d.code for d in validate_items(many, ARDUPILOT, "x")] == ["MC503"]
    assert validate_items(many[1:], ARDUPILOT, "x") == []
    assert validate_items(many, PX4, "x") == []


def test_relative_altitudes_are_above_the_pad() -> None:
    m, p, t, _v = S.build()
    builds, _ = build_sorties(m, p, sample_fleet(m, t))
    items = builds[("d1", 0)].mission.items
    takeoff = next(it for it in items if it.command == Cmd.NAV_TAKEOFF)
    assert takeoff.frame == Frame.GLOBAL_RELATIVE_ALT
    assert takeoff.alt == pytest.approx(11.2 - 0.5, abs=0.01)
    land = items[-1]
    assert land.command == Cmd.NAV_LAND and abs(land.alt) < 0.01
    assert np.isclose(builds[("d1", 0)].mission.home_alt_amsl, 20.5)


def test_ardupilot_rules_on_holds_and_speeds() -> None:
    frac = [MissionItem(int(Cmd.NAV_WAYPOINT), 3, (2.5, 0, 0, 0), 1, 1, 5.0)]
    slow = [MissionItem(int(Cmd.DO_CHANGE_SPEED), 2, (1.0, 0.1, -1.0, 0.0))]
    assert [d.code for d in validate_items(frac + slow, ARDUPILOT, "x")] == ["MC502", "MC502"]
    assert "NAV_DELAY" in (validate_items(frac, ARDUPILOT, "x")[0].hint or "")
    assert validate_items(frac + slow, PX4, "x") == []


def test_take_off_climbs_at_least_the_firmware_minimum() -> None:
    for fw, profile in ((Firmware.ARDUPILOT, ARDUPILOT), (Firmware.PX4, PX4)):
        m, p, t, _v = S.build(firmware=fw, drones=("d3",))  # d3 climbs only 4.5 m
        builds, diags = build_sorties(m, p, sample_fleet(m, t))
        assert diags == []
        path = builds[("d3", 0)].mission.flown
        assert path.nodes[1].position[2] - path.nodes[0].position[2] >= (
            profile.min_takeoff_climb - 1e-3
        )
        takeoff = next(
            it for it in builds[("d3", 0)].mission.items if it.command == Cmd.NAV_TAKEOFF
        )
        assert takeoff.alt >= profile.min_takeoff_climb - 1e-3


def test_items_carry_every_wait_of_the_path_model() -> None:
    """Reading the items back (nav items in order, waits from param1 and NAV_DELAY) gives the
    nodes and holds of the autopilot path the safety check flew."""
    for fw in (Firmware.ARDUPILOT, Firmware.PX4):
        m, p, t, _v = S.build(firmware=fw, drones=("d1", "d2", "d3"))
        builds, _ = build_sorties(m, p, sample_fleet(m, t))
        for b in builds.values():
            items = list(b.mission.items)
            if items[0].command == Cmd.NAV_DELAY:
                items = items[1:]  # the wait for take-off, before the path starts
            navs: list[tuple[MissionItem, float]] = []
            for it in items:
                if it.has_position:
                    hold = it.params[0] if it.command == Cmd.NAV_WAYPOINT else 0.0
                    navs.append((it, hold))
                elif it.command == Cmd.NAV_DELAY:
                    last, hold = navs[-1]
                    navs[-1] = (last, hold + it.params[0])
            nodes = b.mission.flown.nodes[1:]
            assert len(navs) == len(nodes)
            for (it, hold), node in zip(navs, nodes, strict=True):
                assert hold == pytest.approx(node.hold, abs=0.006)
                assert (it.command == Cmd.NAV_LAND) == (node is nodes[-1])


def test_slow_first_leg_waits_after_take_off() -> None:
    """A drone that hovers after its climb: the wait is a NAV_DELAY after NAV_TAKEOFF."""
    import dataclasses

    keys = [
        (0.0, S.P3),
        (6.0, (21.0, -6.0, 5.0)),
        (12.0, (21.05, -6.0, 5.0)),  # 5 cm in 6 s: slower than any autopilot flies
        (16.0, (23.0, -2.0, 5.0)),
        (20.0, (26.5, -2.5, 5.0)),
        (25.0, (28.0, 3.0, 5.0)),
        (28.0, (28.0, 3.0, 5.0)),
        (33.0, (26.5, -2.5, 5.0)),
        (37.0, (23.0, -2.0, 5.0)),
        (41.0, (21.0, -6.0, 5.0)),
        (47.0, S.P3),
    ]
    m, p, t, _v = S.build(drones=("d3",))
    traj = dataclasses.replace(t, drones=(S._named(S._eased(keys, S.HORIZON), "d3"),))
    sortie = dataclasses.replace(
        p.drones[0].sorties[0], land=47.0, refill_end=47.0, visits=(S.Visit("t9", 25.0, 28.0),)
    )
    plan = dataclasses.replace(p, drones=(dataclasses.replace(p.drones[0], sorties=(sortie,)),))
    builds, diags = build_sorties(m, plan, sample_fleet(m, traj))
    assert diags == []
    b = builds[("d3", 0)]
    assert b.mission.flown.nodes[1].hold > 4.0
    items = b.mission.items
    k = next(i for i, it in enumerate(items) if it.command == Cmd.NAV_TAKEOFF)
    assert items[k + 1].command == Cmd.NAV_DELAY
    assert items[k + 1].params[0] == pytest.approx(b.mission.flown.nodes[1].hold, abs=0.006)
