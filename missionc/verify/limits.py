"""Velocity and acceleration limits on the continuous primitive profile.

Input: a mission and a trajectory. Output: one `LimitCheck` per drone, quantity (velocity or
acceleration) and axis, with the exact peak over the continuous profile and where it occurs,
and diagnostics (MC403) for the limits exceeded and for velocity jumps at waypoints.

Per segment and axis the acceleration peaks at s = 1 − 1/√3 with (5/√3)|δ|/T², and the
velocity is monotone, so its peak is at an end: |v_{k−1}| or |v_{k−1} + (15/8)δ/T| (the end
velocity of the primitive, which must equal the next stored waypoint velocity).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic
from missionc.ir.mission import Mission
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.ir.verdict import LimitCheck
from missionc.vehicle.primitives import PEAK_ACCEL_AT, PEAK_ACCEL_GAIN, VELOCITY_GAIN, delta

FloatArray = NDArray[np.float64]

AXES = ("x", "y", "z")
CONTINUITY_TOL = 1e-6
"""m/s: allowed mismatch between a primitive's end velocity and the next waypoint's."""


def _arrays(d: DroneTrajectory) -> tuple[FloatArray, FloatArray]:
    return np.asarray(d.positions, dtype=np.float64), np.asarray(d.velocities, dtype=np.float64)


def drone_limits(
    mission: Mission, traj: DroneTrajectory, period: float
) -> tuple[list[LimitCheck], list[Diagnostic]]:
    """The six limit checks of one drone and its MC403 diagnostics."""
    drone = mission.drone(traj.drone)
    p, v = _arrays(traj)
    checks: list[LimitCheck] = []
    diags: list[Diagnostic] = []
    if p.shape[0] < 2:
        for j, ax in enumerate(AXES):
            checks.append(
                LimitCheck(drone.name, f"velocity_{ax}", abs(v[0, j]), drone.v_max[j], 0.0)
            )
            checks.append(LimitCheck(drone.name, f"acceleration_{ax}", 0.0, drone.a_max[j], 0.0))
        return checks, diags
    d = delta(p, v, period)
    v_end = v[:-1] + VELOCITY_GAIN * d / period  # end velocity of each segment
    jump = np.abs(v_end - v[1:])
    if jump.max() > CONTINUITY_TOL:
        k, j = (int(i) for i in np.unravel_index(int(np.argmax(jump)), jump.shape))
        diags.append(
            Diagnostic(
                "MC403",
                f"velocity of `{drone.name}` jumps by {jump[k, j]:.3g} m/s along {AXES[j]} at "
                f"waypoint t = {(k + 1) * period:g} s (the primitive's end velocity differs "
                "from the next waypoint's)",
                drone.span,
                hint="a trajectory must satisfy v_k = v_{k−1} + (15/8)·δ/T at every waypoint",
            )
        )
    a_peak = PEAK_ACCEL_GAIN * np.abs(d) / period**2
    v_both = np.stack([np.abs(v[:-1]), np.abs(v_end)], axis=0)  # [2, N, 3]
    v_peak = v_both.max(axis=0)
    for j, ax in enumerate(AXES):
        kv = int(np.argmax(v_peak[:, j]))
        at_end = bool(v_both[1, kv, j] >= v_both[0, kv, j])
        tv = (kv + (1 if at_end else 0)) * period
        ka = int(np.argmax(a_peak[:, j]))
        ta = (ka + PEAK_ACCEL_AT) * period
        cv = LimitCheck(drone.name, f"velocity_{ax}", float(v_peak[kv, j]), drone.v_max[j], tv)
        cacc = LimitCheck(
            drone.name, f"acceleration_{ax}", float(a_peak[ka, j]), drone.a_max[j], ta
        )
        checks.extend([cv, cacc])
        for c, unit in ((cv, "m/s"), (cacc, "m/s²")):
            if not c.ok:
                diags.append(
                    Diagnostic(
                        "MC403",
                        f"{c.quantity.replace('_', ' ')} of `{drone.name}` peaks at "
                        f"{c.peak:.3f} {unit} at t = {c.time:.2f} s, above its limit "
                        f"{c.limit:g} {unit}",
                        drone.span,
                        hint="the limit holds on the continuous profile between waypoints; "
                        "give the leg more time or raise the drone's limit",
                    )
                )
    return checks, diags


def check_limits(
    mission: Mission, trajectory: Trajectory
) -> tuple[list[LimitCheck], list[Diagnostic]]:
    """Limit checks of every drone (in trajectory order) and the MC403 diagnostics."""
    checks: list[LimitCheck] = []
    diags: list[Diagnostic] = []
    for d in trajectory.drones:
        c, g = drone_limits(mission, d, trajectory.period)
        checks.extend(c)
        diags.extend(g)
    return checks, diags
