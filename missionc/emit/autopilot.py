"""From the plan and trajectory to per-sortie missions, and the check of what will be flown.

Input: Mission, Plan, Trajectory. Output: dense samples of every drone, a `SortieMission`
per (drone, sortie) (reduced waypoints → items, validated against the firmware: MC502,
MC503), the fleet's autopilot positions over the whole horizon, and MC501 when that flown
path breaks a safety clause (workspace, obstacles, separation between the drones' autopilot
paths), judged by `missionc.verify.safety.check_safety`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic
from missionc.emit.item_check import validate_items
from missionc.emit.sortie_items import SortieMission, build_sortie, file_items, sortie_start
from missionc.emit.waypoints import cruise_window, deviation, path_positions, reduce_sortie
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.vehicle.autopilot_path import COORDINATE_RESOLUTION
from missionc.vehicle.firmware import profile_for
from missionc.vehicle.primitives import sample
from missionc.verify.safety import check_safety

FloatArray = NDArray[np.float64]

CATCH_UP = 0.95
"""Fraction of the drone's speed limit a leg may use to catch up after a slow take-off."""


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
    """A sortie's mission and how far its autopilot path strays from the trajectory: while
    cruising (bounded by the path tolerance) and over the whole sortie (take-off climb and
    landing descent included, where the autopilot's vertical moves rule)."""

    mission: SortieMission
    max_deviation: float
    deviation_time: float
    sortie_deviation: float = 0.0


def build_sorties(
    mission: Mission, plan: Plan, fleet: FleetSamples
) -> tuple[dict[tuple[str, int], SortieBuild], list[Diagnostic]]:
    """Reduce, itemise and validate every sortie; diagnostics MC502/MC503 (empty if fine)."""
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
            )
            start = sortie_start(mission, sortie, previous)
            sm = build_sortie(mission, sortie, path, profile, start)
            where = f"drone `{dp.drone}` sortie {sortie.index}"
            diags.extend(validate_items(file_items(sm, profile), profile, where))
            dev, t_dev = deviation(sm.flown, fleet.times, samples.pos, cruise_window(sm.flown))
            whole, _t = deviation(
                sm.flown, fleet.times, samples.pos, (sm.flown.takeoff, sm.flown.land)
            )
            if dev > tol + COORDINATE_RESOLUTION:
                diags.append(
                    Diagnostic(
                        "MC503",
                        f"{where}: the autopilot path is {dev:.3f} m from the trajectory at "
                        f"t = {t_dev:.2f} s, more than the path tolerance {tol:g} m",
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
