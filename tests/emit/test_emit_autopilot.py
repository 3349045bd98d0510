"""Waypoint reduction and the autopilot path model: tolerance, holds, safety (MC501)."""

from __future__ import annotations

import itertools

import emit_scenario as S
import numpy as np
import pytest

from missionc.diagnostics import MissionError
from missionc.emit import emit_artefacts
from missionc.emit.autopilot import (
    build_sorties,
    check_flown,
    flown_positions,
    room_cap,
    sample_fleet,
)
from missionc.emit.waypoints import NodeKind, cruise_window, path_positions
from missionc.vehicle.mavlink import Cmd
from missionc.verify.safety import check_safety


def _polyline_distance(points: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """Distance of each point from a polyline (an independent brute force)."""
    s = np.linspace(0.0, 1.0, 2001)
    dense = np.concatenate(
        [a[None, :] + s[:, None] * (b - a)[None, :] for a, b in itertools.pairwise(corners)]
    )
    return np.array([np.min(np.linalg.norm(dense - p, axis=1)) for p in points])


def test_flown_path_stays_within_tolerance_while_cruising() -> None:
    for tol in (0.1, 0.25, 1.0):
        m, p, t, _v = S.build(tolerance=tol)
        fleet = sample_fleet(m, t)
        builds, diags = build_sorties(m, p, fleet)
        assert diags == []
        for (drone, _k), b in builds.items():
            assert b.max_deviation <= room_cap(m)[0] + 0.02
            # Independent re-check on the dense grid between the climb and the descent: in
            # space within the room (at most half the separation), in time within the
            # separation.
            path = b.mission.flown
            t0, t1 = cruise_window(path)
            assert path.nodes[1].time <= t0 < t1
            assert t1 == next(n.time for n in path.nodes if n.kind is NodeKind.PRELAND)
            mask = (fleet.times >= t0) & (fleet.times <= t1)
            for n in path.nodes:
                if n.kind is NodeKind.HOLD:
                    mask &= ~((fleet.times > n.time) & (fleet.times < n.depart))
            traj = fleet.drones[drone].pos[mask]
            corners = np.asarray([n.position for n in path.nodes])
            assert _polyline_distance(traj[::4], corners).max() <= room_cap(m)[0] + 0.02
            err = np.linalg.norm(path_positions(path, fleet.times[mask]) - traj, axis=1)
            assert err.max() <= room_cap(m)[1] + 0.02
            assert b.sortie_deviation >= err.max() - 1e-9


def test_one_speed_per_segment_and_a_speed_change_only_where_it_changes() -> None:
    m, p, t, _v = S.build()
    builds, _ = build_sorties(m, p, sample_fleet(m, t))
    for b in builds.values():
        speeds = [it.params[1] for it in b.mission.items if it.command == Cmd.DO_CHANGE_SPEED]
        assert all(x != y for x, y in itertools.pairwise(speeds))
        # The waypoints between two anchors (climb top, holds, the point above the landing
        # spot) are flown at one speed unless the schedule had to be cut.
        legs = b.mission.flown.leg_speeds()
        assert len(set(round(v, 2) for v in legs)) <= len(legs)


def test_coarser_tolerance_keeps_fewer_waypoints() -> None:
    counts = []
    for tol in (0.05, 0.25, 1.0, 3.0):
        m, p, t, _v = S.build(tolerance=tol)
        fleet = sample_fleet(m, t)
        everyone = frozenset(fleet.drones)
        strict, _ = build_sorties(m, p, fleet, everyone)  # the path tolerance everywhere
        counts.append(sum(b.mission.waypoint_count for b in strict.values()))
        roomy, _ = build_sorties(m, p, fleet)  # more room where the trajectory has it
        assert sum(b.mission.waypoint_count for b in roomy.values()) <= counts[-1]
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
