"""From the plan and trajectory to per-sortie missions, and the check of what will be flown.

Input: Mission, Plan, Trajectory. Output: dense samples of every drone, a `SortieMission`
per (drone, sortie) (reduced waypoints → items, validated against the firmware: MC502,
MC503), the fleet's autopilot positions over the whole horizon, and MC501 when that flown
path breaks a safety clause (workspace, obstacles, separation between the drones' autopilot
paths), judged by `missionc.verify.safety.check_safety`.

How far the autopilot path may stray from the trajectory is the room the trajectory has
(`path_room`): in space, the path tolerance near obstacles and the workspace's faces, and
more in the open (what keeps `path_tolerance + ε` of the obstacle clearance the trajectory
has, up to half the separation); in time, the path tolerance near other drones and more
where they are far (what their distance exceeds the separation and ε by, half of it while
the other drone flies too, up to the separation). Each segment of a sortie is flown at one
speed within that room (`missionc.emit.waypoints`); the drones of a pair whose autopilot
paths still come closer than the separation are reduced again within the path tolerance
everywhere (which the trajectory's own margins cover) before the safety check has the last
word (`build_checked`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic
from missionc.emit.item_check import validate_items
from missionc.emit.sortie_items import SortieMission, build_sortie, sortie_start, upload_items
from missionc.emit.waypoints import (
    Room,
    cruise_window,
    deviation,
    path_distance,
    path_positions,
    reduce_sortie,
)
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.solid import distance
from missionc.ir.trajectory import Trajectory
from missionc.vehicle.autopilot_path import COORDINATE_RESOLUTION
from missionc.vehicle.firmware import profile_for
from missionc.vehicle.primitives import sample
from missionc.verify.safety import check_safety, check_separation

FloatArray = NDArray[np.float64]

CATCH_UP = 0.95
"""Fraction of the drone's speed limit a leg may use to catch up after a slow take-off."""


def room_cap(mission: Mission) -> tuple[float, float]:
    """m: the most the autopilot path strays from the trajectory in space (half the
    separation) and at equal times (the separation), never less than the path tolerance."""
    tol, gamma = mission.export.path_tolerance, mission.safety.separation
    return max(tol, gamma / 2.0), max(tol, gamma)


def _in_flight(plan: Plan, drone: str, times: FloatArray) -> FloatArray:
    """Per sample [K]: 1.0 while the drone flies one of its sorties, else 0.0 (on the
    ground its autopilot path is its trajectory)."""
    out = np.zeros(times.shape[0])
    for dp in plan.drones:
        if dp.drone == drone:
            for s in dp.sorties:
                out[(times >= s.takeoff - 1e-9) & (times <= s.refill_end + 1e-9)] = 1.0
    return out


def _clearance(mission: Mission, pos: FloatArray) -> FloatArray:
    """Per sample [K]: the distance to the nearest obstacle (its solid) and to the
    workspace's faces."""
    lo, hi = np.asarray(mission.workspace.lo), np.asarray(mission.workspace.hi)
    out: FloatArray = np.min(np.minimum(pos - lo[None, :], hi[None, :] - pos), axis=1)
    for ob in mission.obstacles:
        out = np.minimum(out, distance(ob.solid, pos))
    return out


def path_room(
    mission: Mission,
    plan: Plan,
    fleet: FleetSamples,
    on_schedule: frozenset[str] = frozenset(),
) -> dict[str, Room]:
    """Per drone, how far its autopilot path may stray from its trajectory at each sample
    (see the module docstring); the path tolerance everywhere for the drones `on_schedule`.
    At equal times a drone may use what another drone's distance exceeds `separation + ε`
    by, half of it while that one flies too."""
    tol = mission.export.path_tolerance
    cap_space, cap_time = room_cap(mission)
    eps, gamma = mission.safety.epsilon, mission.safety.separation
    flying = {name: _in_flight(plan, name, fleet.times) for name in fleet.drones}
    out: dict[str, Room] = {}
    for name, s in fleet.drones.items():
        if name in on_schedule:
            out[name] = Room.uniform(s.pos.shape[0], tol)
            continue
        space = np.clip(_clearance(mission, s.pos) - (eps + tol), tol, cap_space)
        schedule = np.full(s.pos.shape[0], np.inf)
        for other, o in fleet.drones.items():
            if other != name:
                spare = np.linalg.norm(s.pos - o.pos, axis=1) - gamma - eps
                schedule = np.minimum(schedule, spare / (1.0 + flying[other]))
        out[name] = Room(space, np.clip(schedule, tol, cap_time))
    return out


@dataclass(frozen=True, slots=True)
class DroneSamples:
    """Dense samples of one drone: positions, velocities, accelerations [K, 3]."""

    pos: FloatArray
    vel: FloatArray
    acc: FloatArray


@dataclass(frozen=True, slots=True)
class FleetSamples:
    times: FloatArray
    drones: Mapping[str, DroneSamples]


def sample_fleet(mission: Mission, trajectory: Trajectory) -> FleetSamples:
    """Every drone's trajectory sampled at T_s on one common grid (drones by name)."""
    times: FloatArray | None = None
    out: dict[str, DroneSamples] = {}
    for dt in sorted(trajectory.drones, key=lambda d: d.drone):
        t, p, v, a = sample(dt, trajectory.period, mission.timing.sample_period)
        if times is None:
            times = t
        elif t.shape != times.shape:
            raise ValueError(f"trajectory of `{dt.drone}` has another length than the others")
        out[dt.drone] = DroneSamples(p, v, a)
    if times is None:
        times = np.zeros(1)
    return FleetSamples(times, out)


@dataclass(frozen=True, slots=True)
class SortieBuild:
    """A sortie's mission and how far its autopilot path strays from the trajectory: in space
    while cruising (`max_deviation`, bounded by the path tolerance, at `deviation_time`) and
    at equal times over the whole sortie (`sortie_deviation`: the one-speed schedule, the
    take-off climb and the landing descent, where the autopilot's vertical moves rule)."""

    mission: SortieMission
    max_deviation: float
    deviation_time: float
    sortie_deviation: float = 0.0


def build_sorties(
    mission: Mission, plan: Plan, fleet: FleetSamples, on_schedule: frozenset[str] = frozenset()
) -> tuple[dict[tuple[str, int], SortieBuild], list[Diagnostic]]:
    """Reduce, itemise and validate every sortie; diagnostics MC502/MC503 (empty if fine).
    The drones `on_schedule` follow their trajectory within the path tolerance, the others
    within `path_room`."""
    exp = mission.export
    profile = profile_for(exp.firmware)
    diags: list[Diagnostic] = []
    tol = exp.path_tolerance
    if tol < COORDINATE_RESOLUTION:
        diags.append(
            Diagnostic(
                "MC503",
                f"export.path_tolerance {tol:g} m is finer than mission coordinates can be "
                f"written ({COORDINATE_RESOLUTION:g} m: 1e-7 degree, millimetre altitudes)",
                mission.span,
                f"use a path tolerance of at least {COORDINATE_RESOLUTION:g} m",
            )
        )
        return {}, diags
    builds: dict[tuple[str, int], SortieBuild] = {}
    rooms = path_room(mission, plan, fleet, on_schedule)
    for dp in sorted(plan.drones, key=lambda p: p.drone):
        samples = fleet.drones[dp.drone]
        previous = None
        for sortie in sorted(dp.sorties, key=lambda s: s.index):
            path = reduce_sortie(
                fleet.times,
                samples.pos,
                sortie,
                tol,
                mission.timing.sample_period,
                profile,
                CATCH_UP * float(np.linalg.norm(mission.drone(dp.drone).v_max)),
                rooms[dp.drone],
            )
            start = sortie_start(mission, sortie, previous)
            sm = build_sortie(mission, sortie, path, profile, start)
            where = f"drone `{dp.drone}` sortie {sortie.index}"
            diags.extend(validate_items(upload_items(sm, profile), profile, where))
            dev, t_dev, over = path_distance(
                sm.flown, fleet.times, samples.pos, cruise_window(sm.flown), rooms[dp.drone].space
            )
            whole, _t = deviation(
                sm.flown, fleet.times, samples.pos, (sm.flown.takeoff, sm.flown.land)
            )
            if over > COORDINATE_RESOLUTION:
                diags.append(
                    Diagnostic(
                        "MC503",
                        f"{where}: the autopilot path passes {dev:.3f} m from the trajectory "
                        f"at t = {t_dev:.2f} s, more than the {dev - over:.3f} m it has room "
                        f"for there (path tolerance {tol:g} m)",
                        mission.drone(dp.drone).span,
                        "raise export.path_tolerance",
                    )
                )
            diags.extend(_speed_check(mission, sm, where))
            nxt = [x for x in dp.sorties if x.index > sortie.index]
            if nxt and sm.flown.land > sortie.refill_end + 1e-6:
                diags.append(
                    Diagnostic(
                        "MC503",
                        f"{where}: the autopilot's landing descent ends at t = "
                        f"{sm.flown.land:.2f} s, after the refill should end "
                        f"(t = {sortie.refill_end:g} s)",
                        mission.drone(dp.drone).span,
                        "the firmware lands slower than the trajectory descends; "
                        "lower the approach height or give the refill more time",
                    )
                )
            builds[(dp.drone, sortie.index)] = SortieBuild(sm, dev, t_dev, whole)
            previous = sortie
    return builds, diags


def _speed_check(mission: Mission, sm: SortieMission, where: str) -> list[Diagnostic]:
    """MC503 when a leg must be flown faster than the drone can to arrive when planned (the
    trajectory breaks its limits, or the firmware's take-off climb is slower than planned)."""
    drone = mission.drone(sm.drone)
    limit = float(np.linalg.norm(drone.v_max)) * 1.05
    speeds = sm.flown.leg_speeds()
    out: list[Diagnostic] = []
    for k, v in enumerate(speeds):
        if v > limit or not np.isfinite(v):
            node = sm.flown.nodes[k + 2]
            out.append(
                Diagnostic(
                    "MC503",
                    f"{where}: to reach the waypoint of t = {node.time:.2f} s on time the "
                    f"autopilot would fly {v:.2f} m/s, more than `{drone.name}` can "
                    f"({limit / 1.05:.2f} m/s)",
                    drone.span,
                    "the trajectory outruns the drone's velocity limits here, or the "
                    "firmware's take-off climb is slower than the trajectory's climb",
                )
            )
            break
    return out


def flown_positions(
    fleet: FleetSamples, builds: Mapping[tuple[str, int], SortieBuild]
) -> dict[str, FloatArray]:
    """Per drone, the trajectory with every sortie replaced by its autopilot path [K, 3]."""
    t = fleet.times
    out = {name: s.pos.copy() for name, s in fleet.drones.items()}
    for (drone, _k), build in sorted(builds.items()):
        path = build.mission.flown
        mask = (t >= path.takeoff - 1e-9) & (t <= path.land + 1e-9)
        out[drone][mask] = path_positions(path, t[mask])
    return out


def drop_linear_samples(
    times: FloatArray, positions: Mapping[str, FloatArray], atol: float = 1e-9
) -> tuple[FloatArray, dict[str, FloatArray]]:
    """The same piecewise-linear paths on fewer samples: a sample is dropped when every drone
    moves at constant velocity across it (zero second difference on the uniform grid), so the
    straight segments between the kept samples are exactly the segments they replace and a
    segment-exact safety check gives the same verdict."""
    t = np.asarray(times, dtype=np.float64)
    keep = np.zeros(t.shape[0], dtype=bool)
    keep[[0, -1]] = True
    for p in positions.values():
        if p.shape[0] > 2:
            bend = np.max(np.abs(p[2:] - 2.0 * p[1:-1] + p[:-2]), axis=1) > atol
            keep[1:-1] |= bend
    return t[keep], {name: np.asarray(p)[keep] for name, p in positions.items()}


def separation_conflicts(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> frozenset[str]:
    """The drones of every pair whose paths come closer than the separation."""
    t_kept, p_kept = drop_linear_samples(times, positions)
    names = sorted(p_kept)
    out: set[str] = set()
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            if check_separation(mission, t_kept, {a: p_kept[a], b: p_kept[b]}):
                out.update((a, b))
    return frozenset(out)


def build_checked(
    mission: Mission, plan: Plan, fleet: FleetSamples
) -> tuple[dict[tuple[str, int], SortieBuild], list[Diagnostic]]:
    """`build_sorties`, the drones whose one-speed paths break the separation reduced again
    on the trajectory's schedule, then MC501 for whatever the flown paths still break."""
    builds, diags = build_sorties(mission, plan, fleet)
    if diags:
        return builds, diags
    close = separation_conflicts(mission, fleet.times, flown_positions(fleet, builds))
    if close:
        builds, diags = build_sorties(mission, plan, fleet, close)
        if diags:
            return builds, diags
    return builds, check_flown(mission, fleet.times, flown_positions(fleet, builds))


def check_flown(
    mission: Mission, times: FloatArray, positions: Mapping[str, FloatArray]
) -> list[Diagnostic]:
    """MC501 for every safety finding on the autopilot paths (empty when they are safe).

    Positions are linear between samples (straight legs, holds, the ground); samples where no
    drone bends are dropped before the check (`drop_linear_samples`), which is exact."""
    out: list[Diagnostic] = []
    t_kept, p_kept = drop_linear_samples(times, positions)
    for d in check_safety(mission, t_kept, p_kept):
        out.append(
            Diagnostic(
                "MC501",
                f"autopilot path: {d.message}",
                d.span,
                "lower export.path_tolerance so the straight legs follow the trajectory "
                "more closely",
                notes=(f"found by the safety check as {d.code}", *d.notes),
            )
        )
    return out
