"""Initial guess of the NLP: follow the plan's legs on time.

Input: a drone's `DroneWindows` and the mission's obstacles. Output: waypoint positions and
velocities [N+1, 3]. Each leg is the assignment's leg shape (straight, or over the top of the
obstacles it would cross, `missionc.assign.legs.detour`), each piece flown from rest to rest
with a trapezoid speed profile in its own share of the leg's time, in proportion to its
`rest_time` (the assignment times a leg over the top by its summed per-axis travel,
`travel_time`, less than the pieces' `rest_time` one after another: the trapezoid's ramps
at the primitives' largest velocity step fly each piece in its share within v_max, where the
estimate's 15/8 factor is for a smoothstep); between legs the drone holds the leg's end
point. The positions follow from the waypoint velocities
and the velocities from the positions through the primitive's recursion
v_k = v_{k−1} + (15/8)·δ_k/T, so the guess satisfies the dynamics equalities exactly (and,
with the time, v_max and a_max to a few per cent: smoothstep positions through the recursion
made the velocities ring).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from missionc.assign.legs import Obstacles, detour, mission_obstacles
from missionc.ir.mission import Drone, Mission
from missionc.trajectory.box_windows import DroneWindows
from missionc.vehicle.legtime import STEP_DV, rest_time
from missionc.vehicle.primitives import VELOCITY_GAIN

FloatArray = NDArray[np.float64]


def obstacle_set(mission: Mission) -> Obstacles:
    """The obstacle boxes the legs go over: the assignment's (`mission_obstacles`)."""
    return mission_obstacles(mission)


def _smoothstep(u: FloatArray) -> FloatArray:
    u = np.clip(u, 0.0, 1.0)
    return np.asarray(u**3 * (10.0 - 15.0 * u + 6.0 * u * u), dtype=np.float64)


def _speeds(
    piece: FloatArray, t0: float, dur: float, tau: FloatArray, v: FloatArray, a: FloatArray
) -> FloatArray:
    """The share of `piece` (3,) flown per second at times `tau` [K]: a trapezoid from rest
    at t0 to rest at t0 + dur, its ramps at the primitives' largest velocity step
    (`STEP_DV`·a_max on the decisive axis, raised when `dur` is too short for it) and its
    cruise what covers the piece in `dur` (at most v_max when `dur` is at least the
    piece's `fastest_time`)."""
    d = np.abs(piece)
    with np.errstate(divide="ignore"):
        acc = float(np.min(np.where(d > 0, STEP_DV * a / np.maximum(d, 1e-300), np.inf)))
    acc = max(acc, 4.0 / (dur * dur))
    cruise = (acc * dur - np.sqrt(max(acc * acc * dur * dur - 4.0 * acc, 0.0))) / 2.0
    s = tau - t0
    return np.asarray(
        np.clip(np.minimum(np.minimum(acc * s, acc * (dur - s)), cruise), 0.0, None),
        dtype=np.float64,
    )


def leg_path(
    a: FloatArray,
    b: FloatArray,
    ka: int,
    kb: int,
    drone: Drone,
    obs: Obstacles,
    period: float,
) -> FloatArray:
    """Positions at waypoints ka..kb of one leg ([kb − ka + 1, 3]). Each piece of the leg's
    shape gets its share of the leg's time (in proportion to its `rest_time`) and a trapezoid
    speed profile (`_speeds`); positions follow from the waypoint velocities through the
    primitive's recursion (p_k = p_{k−1} + T·(7/15·v_{k−1} + 8/15·v_k)), so the guess's
    velocity steps are the profile's and its peak accelerations within a_max when the leg
    has the time. Each piece's sampled speeds are scaled to cover it exactly. A leg of one
    period (no waypoint inside) is a smoothstep."""
    pts = np.stack(detour(a, b, obs)) if obs.lo.shape[0] else np.stack([a, b])
    pieces = np.diff(pts, axis=0)
    v_max, a_max = np.asarray(drone.v_max), np.asarray(drone.a_max)
    secs = np.maximum(np.atleast_1d(rest_time(pieces, v_max, a_max)), 1e-9)
    share = secs / float(np.sum(secs))
    n = kb - ka
    if n < 2:
        u = np.linspace(0.0, 1.0, n + 1)
        return np.asarray(a[None, :] + _smoothstep(u)[:, None] * (b - a)[None, :])
    total = n * period
    tau = np.arange(n + 1, dtype=np.float64) * period
    starts = np.concatenate(([0.0], np.cumsum(share)[:-1])) * total
    vel = np.zeros((n + 1, 3))
    for i in range(pieces.shape[0]):
        if not np.any(pieces[i]):
            continue
        w = _speeds(pieces[i], float(starts[i]), float(share[i] * total), tau, v_max, a_max)
        w[0] = w[-1] = 0.0
        if w.sum() <= 0.0:  # a piece between two waypoints: at the nearest inside one
            mid = starts[i] + share[i] * total / 2.0
            w[int(np.clip(round(mid / period), 1, n - 1))] = 1.0
        vel += (w / (w.sum() * period))[:, None] * pieces[i][None, :]
    steps = period * (7.0 / 15.0 * vel[:-1] + 8.0 / 15.0 * vel[1:])
    out = np.vstack([a[None, :], a[None, :] + np.cumsum(steps, axis=0)])
    out[-1] = b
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
    period = mission.timing.period
    p = np.repeat(np.asarray(windows.pad, dtype=np.float64)[None, :], n + 1, axis=0)
    for leg in windows.legs:
        a, b = np.asarray(leg.a, dtype=np.float64), np.asarray(leg.b, dtype=np.float64)
        p[leg.ka : leg.kb + 1] = leg_path(a, b, leg.ka, leg.kb, drone, obs, period)
        p[leg.kb :] = b
    return p, velocities_from_positions(p, period)
