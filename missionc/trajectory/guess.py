"""Initial guess of the NLP: follow the plan's legs on time.

Input: a drone's `DroneWindows` and the mission's obstacles. Output: waypoint positions and
velocities [N+1, 3]. Each leg is the assignment's leg shape (straight, or over the top of the
obstacles it would cross, `missionc.assign.legs.detour`), each piece a rest-to-rest smoothstep
given its own share of the leg's time: in proportion to its `rest_time`, the rule the
assignment timed the leg by (the sum of its pieces' `rest_time`, `path_time`), so a leg the
plan gave that time flies each piece in at least its own; between legs the drone holds the
leg's end point. Velocities follow from the positions through the primitive's recursion
v_k = v_{k−1} + (15/8)·δ_k/T, so the guess satisfies the dynamics equalities exactly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc.assign.legs import Obstacles, detour, mission_obstacles
from missionc.ir.mission import Drone, Mission
from missionc.trajectory.box_windows import DroneWindows
from missionc.vehicle.legtime import rest_time
from missionc.vehicle.primitives import VELOCITY_GAIN

FloatArray = NDArray[np.float64]


def obstacle_set(mission: Mission) -> Obstacles:
    """The obstacle boxes the legs go over: the assignment's (`mission_obstacles`)."""
    return mission_obstacles(mission)


def _smoothstep(u: FloatArray) -> FloatArray:
    u = np.clip(u, 0.0, 1.0)
    return np.asarray(u**3 * (10.0 - 15.0 * u + 6.0 * u * u), dtype=np.float64)


def leg_path(
    a: FloatArray, b: FloatArray, ka: int, kb: int, drone: Drone, obs: Obstacles
) -> FloatArray:
    """Positions at waypoints ka..kb of one leg ([kb − ka + 1, 3])."""
    pts = np.stack(detour(a, b, obs)) if obs.lo.shape[0] else np.stack([a, b])
    pieces = np.diff(pts, axis=0)
    secs = rest_time(pieces, np.asarray(drone.v_max), np.asarray(drone.a_max))
    secs = np.maximum(np.atleast_1d(secs), 1e-9)
    bounds = np.concatenate(([0.0], np.cumsum(secs))) / float(np.sum(secs))
    u = np.linspace(0.0, 1.0, kb - ka + 1)
    out = np.repeat(pts[:1], u.size, axis=0)
    for i in range(pieces.shape[0]):
        w = _smoothstep((u - bounds[i]) / max(bounds[i + 1] - bounds[i], 1e-12))
        out = out + w[:, None] * pieces[i][None, :]
    return out


def velocities_from_positions(p: FloatArray, period: float) -> FloatArray:
    """The primitive's velocity recursion from rest: [N+1, 3] positions → velocities."""
    v = np.zeros_like(p)
    for k in range(1, p.shape[0]):
        d = p[k] - p[k - 1] - period * v[k - 1]
        v[k] = v[k - 1] + VELOCITY_GAIN * d / period
    return v


def drone_guess(
    mission: Mission, windows: DroneWindows, n: int, obs: Obstacles
) -> tuple[FloatArray, FloatArray]:
    """Guess positions and velocities [n+1, 3] of one drone."""
    drone = mission.drone(windows.drone)
    p = np.repeat(np.asarray(windows.pad, dtype=np.float64)[None, :], n + 1, axis=0)
    for leg in windows.legs:
        a, b = np.asarray(leg.a, dtype=np.float64), np.asarray(leg.b, dtype=np.float64)
        p[leg.ka : leg.kb + 1] = leg_path(a, b, leg.ka, leg.kb, drone, obs)
        p[leg.kb :] = b
    return p, velocities_from_positions(p, mission.timing.period)
