"""Waypoint reduction and the autopilot path model: tolerance, holds, safety (MC501)."""

from __future__ import annotations

import emit_scenario as S
import numpy as np
import pytest

from missionc.diagnostics import MissionError
from missionc.emit import emit_artefacts
from missionc.emit.autopilot import build_sorties, check_flown, flown_positions, sample_fleet
from missionc.emit.waypoints import NodeKind, cruise_window, path_positions
from missionc.verify.safety import check_safety


def test_flown_path_stays_within_tolerance_while_cruising() -> None:
    for tol in (0.1, 0.25, 1.0):
        m, p, t, _v = S.build(tolerance=tol)
        fleet = sample_fleet(m, t)
        builds, diags = build_sorties(m, p, fleet)
        assert diags == []
        for (drone, _k), b in builds.items():
            assert b.max_deviation <= tol + 0.02
            # Independent re-check on the dense grid between the climb and the descent.
            path = b.mission.flown
            t0, t1 = cruise_window(path)
            assert path.nodes[1].time <= t0 < t1
            assert t1 == next(n.time for n in path.nodes if n.kind is NodeKind.PRELAND)
            assert b.sortie_deviation >= b.max_deviation
            mask = (fleet.times >= t0) & (fleet.times <= t1)
            err = np.linalg.norm(
                path_positions(path, fleet.times[mask]) - fleet.drones[drone].pos[mask], axis=1
            )
            assert err.max() <= tol + 0.02


def test_coarser_tolerance_keeps_fewer_waypoints() -> None:
    counts = []
    for tol in (0.05, 0.25, 1.0, 3.0):
        m, p, t, _v = S.build(tolerance=tol)
        builds, _ = build_sorties(m, p, sample_fleet(m, t))
        counts.append(sum(b.mission.waypoint_count for b in builds.values()))
    assert counts == sorted(counts, reverse=True) and counts[0] > counts[-1]
    # Far fewer waypoints than samples (64 s of flight at 20 Hz).
    assert counts[1] < 0.1 * 64 * 20


def test_holds_are_kept_inside_the_targets_for_the_whole_visit() -> None:
    m, p, t, _v = S.build(tolerance=1.0)
    fleet = sample_fleet(m, t)
    builds, _ = build_sorties(m, p, fleet)
    for dp in p.drones:
        for s in dp.sorties:
            path = builds[(s.drone, s.index)].mission.flown
            for visit in s.visits:
                ts = np.linspace(visit.start, visit.end, 31)
                box = m.target(visit.target).box
                for q in path_positions(path, ts):
                    assert box.contains((float(q[0]), float(q[1]), float(q[2])))
            kinds = [n.kind for n in path.nodes]
            assert kinds[:2] == [NodeKind.PAD, NodeKind.TAKEOFF] and kinds[-1] is NodeKind.LAND
            assert [n.target for n in path.nodes if n.kind is NodeKind.HOLD] == list(s.targets)
            assert path.takeoff == s.takeoff and s.land <= path.land <= s.refill_end + 1.5


def test_take_off_is_vertical_and_landing_descends_vertically() -> None:
    m, p, t, _v = S.build()
    builds, _ = build_sorties(m, p, sample_fleet(m, t))
    for b in builds.values():
        nodes = b.mission.flown.nodes
        pad, climb = nodes[0].position, nodes[1].position
        assert np.hypot(pad[0] - climb[0], pad[1] - climb[1]) < 0.02 and climb[2] > pad[2]
        pre, land = nodes[-2], nodes[-1]
        assert pre.kind is NodeKind.PRELAND
        assert (
            np.hypot(pre.position[0] - land.position[0], pre.position[1] - land.position[1]) < 0.02
        )


def test_autopilot_paths_of_the_scenario_are_safe() -> None:
    m, p, t, _v = S.build()
    fleet = sample_fleet(m, t)
    assert check_safety(m, fleet.times, {d: s.pos for d, s in fleet.drones.items()}) == []
    builds, _ = build_sorties(m, p, fleet)
    assert check_flown(m, fleet.times, flown_positions(fleet, builds)) == []


def test_leg_cutting_through_a_tower_is_mc501() -> None:
    """d3 flies around the corner of tower tw2: with a 5 m tolerance the corner waypoint is
    dropped and the straight leg crosses the tower; with 0.25 m it is kept."""
    drones = ("d3",)
    m, p, t, v = S.build(drones=drones, tolerance=0.25)
    fleet = sample_fleet(m, t)
    assert check_safety(m, fleet.times, {"d3": fleet.drones["d3"].pos}) == []
    emit_artefacts(m, p, t, v, tool_version="0.1.0")
    m5, p5, t5, v5 = S.build(drones=drones, tolerance=5.0)
    with pytest.raises(MissionError) as err:
        emit_artefacts(m5, p5, t5, v5, tool_version="0.1.0")
    codes = [d.code for d in err.value.diagnostics]
    assert codes and set(codes) == {"MC501"}
    d = err.value.diagnostics[0]
    assert "tw2" in d.message and d.span == m5.obstacles[1].span
    assert any("MC402" in n for n in d.notes)


def test_autopilot_paths_breaking_separation_are_mc501() -> None:
    """Two drones' autopilot paths compared with each other, not with the trajectories."""
    m, p, t, _v = S.build()
    fleet = sample_fleet(m, t)
    builds, _ = build_sorties(m, p, fleet)
    flown = flown_positions(fleet, builds)
    # Put d2's flown path 0.5 m from d1's while d1 holds t1 (t = 14..17 s).
    moved = dict(flown)
    k = (fleet.times >= 14.0) & (fleet.times <= 17.0)
    d2 = flown["d2"].copy()
    d2[k] = flown["d1"][k] + np.array([0.5, 0.0, 0.0])
    moved["d2"] = d2
    diags = check_flown(m, fleet.times, moved)
    assert [d.code for d in diags] == ["MC501"] and "d1" in diags[0].message


def test_legs_faster_than_the_drone_are_mc503() -> None:
    import dataclasses

    m, p, t, _v = S.build()
    slow = tuple(dataclasses.replace(d, v_max=(1.0, 1.0, 1.0)) for d in m.drones)
    m_slow = dataclasses.replace(m, drones=slow)
    _b, diags = build_sorties(m_slow, p, sample_fleet(m_slow, t))
    assert diags and {d.code for d in diags} == {"MC503"}
    assert "faster" in diags[0].message or "m/s" in diags[0].message


def test_climb_slower_than_planned_waits_or_catches_up() -> None:
    """The take-off climbs at the firmware's speed: it waits at the top when it is early."""
    from missionc.ir.mission import Firmware
    from missionc.vehicle.firmware import ARDUPILOT, PX4

    for fw, profile in ((Firmware.ARDUPILOT, ARDUPILOT), (Firmware.PX4, PX4)):
        m, p, t, _v = S.build(firmware=fw)
        builds, _ = build_sorties(m, p, sample_fleet(m, t))
        nodes = builds[("d1", 0)].mission.flown.nodes
        climb = nodes[1].position[2] - nodes[0].position[2]
        assert nodes[1].time == pytest.approx(nodes[0].time + climb / profile.takeoff_speed)
        assert nodes[1].depart >= nodes[1].time


def _with_d1_keys(keys: list[S.Key], **kw: object) -> tuple[object, object, object]:
    import dataclasses

    m, p, t, _v = S.build(**kw)  # type: ignore[arg-type]
    d1 = S._named(S._eased(keys, S.HORIZON), "d1")
    traj = dataclasses.replace(t, drones=(d1, *t.drones[1:]))
    return m, p, traj


def test_hold_hovers_midway_through_the_drift() -> None:
    keys = list(S.KEYS["d1"])
    keys[4] = (17.0, (5.2, 0.1, S.HOLD_Z))  # drifts 0.22 m inside t1's box during the hold
    m, p, t = _with_d1_keys(keys)
    fleet = sample_fleet(m, t)  # type: ignore[arg-type]
    builds, diags = build_sorties(m, p, fleet)  # type: ignore[arg-type]
    assert diags == []
    hold = next(n for n in builds[("d1", 0)].mission.flown.nodes if n.target == "t1")
    assert hold.position == pytest.approx((5.1, 0.05, S.HOLD_Z), abs=0.02)
    assert builds[("d1", 0)].max_deviation <= 0.25 + 0.02


def test_late_take_off_catches_up_at_the_first_reachable_waypoint() -> None:
    from missionc.ir.mission import Firmware

    keys = list(S.KEYS["d1"])
    keys[1:3] = [(5.0, (5.5, -7.5, S.HOLD_Z))]  # 10.7 m up in 3 s; PX4 takes off at 1.5 m/s
    m, p, t = _with_d1_keys(keys, firmware=Firmware.PX4)
    builds, diags = build_sorties(m, p, sample_fleet(m, t))  # type: ignore[arg-type]
    assert diags == []
    nodes = builds[("d1", 0)].mission.flown.nodes
    t_top = 2.0 + (nodes[1].position[2] - nodes[0].position[2]) / 1.5
    assert nodes[1].time == pytest.approx(t_top) and nodes[1].hold == 0.0
    speeds = builds[("d1", 0)].mission.flown.leg_speeds()
    assert max(speeds) <= 0.95 * float(np.linalg.norm((3.0, 3.0, 2.0))) + 1e-9
    assert nodes[2].time > t_top
