"""Quintic motion primitives (Mueller, Hehn and D'Andrea 2015) between waypoints T apart.

Per axis, segment k runs from waypoint k−1 (p, v, a = 0) to waypoint k (p, free v, a = 0).
With δ = p_k − p_{k−1} − T·v_{k−1} and s = t/T in [0, 1]:

    p(t) = p_{k−1} + v_{k−1}·t + δ·(3/8 s⁵ − 15/8 s⁴ + 5/2 s³)
    v(t) = v_{k−1} + (δ/T)·(15/8 s⁴ − 15/2 s³ + 15/2 s²)
    a(t) = (δ/T²)·(15/2 s³ − 45/2 s² + 15 s)

so v_k = v_{k−1} + (15/8)·δ/T, the peak |a| is (5/√3)|δ|/T² (at s = 1 − 1/√3), the velocity is
monotone on each segment (its peak is at a waypoint) and ∫a² dt = (30/7)·δ²/T³.

Input: waypoints (numpy arrays or CasADi expressions). Output: dense samples every T_s.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from missionc.ir.trajectory import DroneTrajectory
from missionc.vehicle.clock import samples_per_period

FloatArray = NDArray[np.float64]

VELOCITY_GAIN = 15.0 / 8.0
"""v_k = v_{k−1} + VELOCITY_GAIN · δ / T."""
PEAK_ACCEL_GAIN = 5.0 / math.sqrt(3.0)
"""max |a| on a segment = PEAK_ACCEL_GAIN · |δ| / T²."""
PEAK_ACCEL_AT = 1.0 - 1.0 / math.sqrt(3.0)
"""s = t/T where |a| peaks on a segment."""
ENERGY_GAIN = 30.0 / 7.0
"""∫ a² dt over a segment = ENERGY_GAIN · δ² / T³ (per axis)."""


def shape_position(s: FloatArray) -> FloatArray:
    """c(s) with p = p0 + v0·t + δ·c(s)."""
    return 0.375 * s**5 - 1.875 * s**4 + 2.5 * s**3


def shape_velocity(s: FloatArray) -> FloatArray:
    """g(s) with v = v0 + (δ/T)·g(s)."""
    return 1.875 * s**4 - 7.5 * s**3 + 7.5 * s**2


def shape_acceleration(s: FloatArray) -> FloatArray:
    """h(s) with a = (δ/T²)·h(s)."""
    return 7.5 * s**3 - 22.5 * s**2 + 15.0 * s


def delta(positions: FloatArray, velocities: FloatArray, period: float) -> FloatArray:
    """δ per segment: positions, velocities [N+1, 3] → [N, 3]."""
    return positions[1:] - positions[:-1] - period * velocities[:-1]


def sample_arrays(
    positions: FloatArray, velocities: FloatArray, period: float, sample_period: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Dense samples of the primitives through waypoints [N+1, 3] (positions and velocities).

    Output: times [K], pos, vel, acc [K, 3] with K = N·S + 1 (S samples per period), the
    first sample at t = 0 and the last at N·T."""
    pos = np.asarray(positions, dtype=np.float64)
    vel = np.asarray(velocities, dtype=np.float64)
    n_seg = pos.shape[0] - 1
    per = samples_per_period(period, sample_period)
    s = np.arange(1, per + 1, dtype=np.float64) / per  # (0, 1]
    t = s * period
    d = delta(pos, vel, period)  # [N, 3]
    c, g, h = shape_position(s), shape_velocity(s), shape_acceleration(s)
    p = pos[:-1, None, :] + vel[:-1, None, :] * t[None, :, None] + d[:, None, :] * c[None, :, None]
    v = vel[:-1, None, :] + (d[:, None, :] / period) * g[None, :, None]
    a = (d[:, None, :] / period**2) * h[None, :, None]
    times = np.concatenate(([0.0], (np.arange(n_seg)[:, None] * period + t[None, :]).ravel()))
    p_all = np.concatenate((pos[:1], p.reshape(-1, 3)))
    v_all = np.concatenate((vel[:1], v.reshape(-1, 3)))
    a_all = np.concatenate((np.zeros((1, 3)), a.reshape(-1, 3)))
    return times, p_all, v_all, a_all


def sample(
    traj: DroneTrajectory, period: float, sample_period: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Dense samples (times [K], pos, vel, acc [K, 3]) of one drone's trajectory."""
    return sample_arrays(
        np.asarray(traj.positions, dtype=np.float64),
        np.asarray(traj.velocities, dtype=np.float64),
        period,
        sample_period,
    )


def delta_bound(a_max: FloatArray | float, period: float) -> FloatArray | float:
    """Largest |δ| on a segment whose peak |a| stays within a_max: a_max·T²·√3/5."""
    return a_max * period * period * math.sqrt(3.0) / 5.0


def peak_acceleration(positions: FloatArray, velocities: FloatArray, period: float) -> FloatArray:
    """Exact peak |a| per segment and axis [N, 3] on the continuous profile."""
    return PEAK_ACCEL_GAIN * np.abs(delta(positions, velocities, period)) / period**2


def peak_velocity(positions: FloatArray, velocities: FloatArray, period: float) -> FloatArray:
    """Exact peak |v| per segment and axis [N, 3]: the velocity is monotone on a segment."""
    del positions, period
    v = np.abs(np.asarray(velocities, dtype=np.float64))
    return np.maximum(v[:-1], v[1:])


def energy(positions: FloatArray, velocities: FloatArray, period: float) -> float:
    """∫ |a|² dt over the whole trajectory (exact for the quintic primitives)."""
    d = delta(positions, velocities, period)
    return float(ENERGY_GAIN * np.sum(d * d) / period**3)


def sampling_matrices(n_periods: int, per: int, period: float, stride: int = 1) -> FloatArray:
    """Linear map from a drone's stacked waypoints to its samples.

    Returns M [K, 2(N+1)] with samples = M @ [P; V] (P, V the [N+1, 3] waypoint arrays),
    taking every `stride`-th of the N·S + 1 dense samples. For CasADi: `DM(M) @ vertcat(P, V)`
    applies the same primitive to symbolic waypoints."""
    n1 = n_periods + 1
    s = np.arange(1, per + 1, dtype=np.float64) / per
    t = s * period
    c = shape_position(s)
    rows = [np.zeros(2 * n1)]
    rows[0][0] = 1.0
    for k in range(n_periods):
        for j in range(per):
            r = np.zeros(2 * n1)
            # p_{k} + v_k t + c (p_{k+1} − p_k − T v_k)
            r[k] += 1.0 - c[j]
            r[k + 1] += c[j]
            r[n1 + k] += t[j] - c[j] * period
            rows.append(r)
    m = np.asarray(rows)
    return m[::stride] if stride > 1 else m


def casadi_samples(p: Any, v: Any, period: float, per: int) -> Any:
    """Symbolic positions at the S·N + 1 dense samples: p, v CasADi [N+1, 3] → [N·S + 1, 3].

    Same formula as `sample_arrays`; the result is linear in (p, v)."""
    import casadi as ca

    n_seg = p.shape[0] - 1
    s = np.arange(1, per + 1, dtype=np.float64) / per
    t = s * period
    c = shape_position(s)
    d = p[1:, :] - p[:-1, :] - period * v[:-1, :]
    blocks = [p[:-1, :] + t[j] * v[:-1, :] + c[j] * d for j in range(per)]  # each [N, 3]
    # interleave: row k·S + j of the result is segment k, sample j
    stacked = ca.vertcat(*blocks)  # [S·N, 3], order j-major
    order = [j * n_seg + k for k in range(n_seg) for j in range(per)]
    return ca.vertcat(p[0, :], stacked[order, :])
