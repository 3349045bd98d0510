"""The quintic primitive's formulas, checked numerically."""

from __future__ import annotations

import casadi as ca
import numpy as np

from missionc.ir.trajectory import DroneTrajectory
from missionc.vehicle import primitives as pr

RNG = np.random.default_rng(7)


def _random_waypoints(n: int) -> tuple[np.ndarray, np.ndarray]:
    pos = np.cumsum(RNG.normal(size=(n + 1, 3)), axis=0)
    vel = np.zeros((n + 1, 3))
    vel[0] = RNG.normal(size=3)
    for k in range(1, n + 1):  # consistent velocities: v_k = v_{k-1} + 15/8 δ/T
        d = pos[k] - pos[k - 1] - 1.0 * vel[k - 1]
        vel[k] = vel[k - 1] + pr.VELOCITY_GAIN * d / 1.0
    return pos, vel


def test_boundary_conditions_and_continuity() -> None:
    pos, vel = _random_waypoints(6)
    t, p, v, a = pr.sample_arrays(pos, vel, 1.0, 0.05)
    assert p.shape == (6 * 20 + 1, 3) and t.shape == (121,)
    np.testing.assert_allclose(p[::20], pos, atol=1e-12)
    np.testing.assert_allclose(v[::20], vel, atol=1e-12)
    np.testing.assert_allclose(a[::20], 0.0, atol=1e-12)
    np.testing.assert_allclose(t[::20], np.arange(7.0))


def test_derivatives_match_finite_differences() -> None:
    pos, vel = _random_waypoints(3)
    t, p, v, a = pr.sample_arrays(pos, vel, 1.0, 0.001)
    dp = np.gradient(p, t, axis=0)
    dv = np.gradient(v, t, axis=0)
    inner = slice(2, -2)
    np.testing.assert_allclose(dp[inner], v[inner], atol=1e-4)
    # the jerk jumps at waypoints: central differences err by O(jump · dt) there
    np.testing.assert_allclose(dv[inner], a[inner], atol=1e-2)


def test_coefficients_of_method_md() -> None:
    T, p0, v0, d = 1.7, 0.3, -0.4, 1.3
    alpha, beta, gamma = 45 * d / T**5, -45 * d / T**4, 15 * d / T**3
    tt = np.linspace(0, T, 11)
    ref = alpha * tt**5 / 120 + beta * tt**4 / 24 + gamma * tt**3 / 6 + v0 * tt + p0
    ours = p0 + v0 * tt + d * pr.shape_position(tt / T)
    np.testing.assert_allclose(ours, ref, atol=1e-12)


def test_peak_acceleration_formula() -> None:
    pos, vel = _random_waypoints(5)
    _, _, _, a = pr.sample_arrays(pos, vel, 1.0, 1e-4)
    per_seg = np.abs(a[1:]).reshape(5, -1, 3).max(axis=1)
    np.testing.assert_allclose(per_seg, pr.peak_acceleration(pos, vel, 1.0), rtol=1e-6)


def test_velocity_monotone_on_each_segment() -> None:
    pos, vel = _random_waypoints(5)
    _, _, v, _ = pr.sample_arrays(pos, vel, 1.0, 1e-3)
    per_seg = np.abs(v[1:]).reshape(5, -1, 3).max(axis=1)
    np.testing.assert_allclose(per_seg, pr.peak_velocity(pos, vel, 1.0), rtol=1e-4)


def test_energy_is_exact() -> None:
    pos, vel = _random_waypoints(4)
    t, _, _, a = pr.sample_arrays(pos, vel, 1.0, 1e-4)
    numeric = np.trapezoid(np.sum(a * a, axis=1), t)
    assert abs(numeric - pr.energy(pos, vel, 1.0)) < 1e-6 * max(1.0, numeric)


def test_sampling_matrix_and_casadi_agree_with_numpy() -> None:
    pos, vel = _random_waypoints(4)
    _, p, _, _ = pr.sample_arrays(pos, vel, 1.0, 0.25)
    m = pr.sampling_matrices(4, 4, 1.0)
    np.testing.assert_allclose(m @ np.vstack([pos, vel]), p, atol=1e-12)
    np.testing.assert_allclose((m[::3] @ np.vstack([pos, vel])), p[::3], atol=1e-12)
    P, V = ca.SX.sym("p", 5, 3), ca.SX.sym("v", 5, 3)
    f = ca.Function("f", [P, V], [pr.casadi_samples(P, V, 1.0, 4)])
    np.testing.assert_allclose(np.asarray(f(pos, vel)), p, atol=1e-12)


def test_sample_of_trajectory_ir() -> None:
    pos, vel = _random_waypoints(2)
    traj = DroneTrajectory(
        "d1", tuple(tuple(map(float, r)) for r in pos), tuple(tuple(map(float, r)) for r in vel)
    )
    t, p, _, _ = pr.sample(traj, 1.0, 0.5)
    assert t.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]
    np.testing.assert_allclose(p[-1], pos[-1])
