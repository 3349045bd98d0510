"""Re-optimise part of a trajectory with its past pinned (the trajectory side of a replan).

Input: the (replanned) Mission and Plan, a base Trajectory (the one flown so far) and, per
drone to re-solve, the waypoint index up to which its base trajectory is kept. Output: a
Trajectory over the whole horizon in which the re-solved drones follow the base up to their
pin and the new plan after it, and every other drone is the base unchanged (held constant in
the NLP, so the re-solved drones keep Γ_dis from them).

The schedule windows of a re-solved drone are clipped to its pin: a window or leg that ended
before it is dropped, one in progress starts at the pin (a leg from the pinned position); a
drone on the ground at its pin stays parked where it is until its next take-off (for the
rest of the horizon when it has no sortie left). If
the re-solved drones alone cannot reach ε against the others held constant, every drone is
re-solved jointly with its own pin (`fallback_pin`), when one is given.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Mission, Vec3
from missionc.ir.plan import Plan
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.stl.lower import lower_scheduled
from missionc.trajectory.box_windows import DroneWindows, all_windows
from missionc.trajectory.clauses import nlp_clauses
from missionc.trajectory.coupling import conflicts, solve_refined
from missionc.trajectory.epigraph import GroupSolution
from missionc.trajectory.guess import drone_guess, obstacle_set
from missionc.trajectory.settings import TrajectorySettings
from missionc.trajectory.solution import dense_positions, drone_ir
from missionc.vehicle.clock import n_periods
from missionc.vehicle.primitives import VELOCITY_GAIN

FloatArray = NDArray[np.float64]

REST_SPEED = 1e-6
"""m/s: a pinned waypoint this slow is at rest (it may start a parked range)."""


def _arrays(d: DroneTrajectory) -> tuple[FloatArray, FloatArray]:
    return np.asarray(d.positions, dtype=np.float64), np.asarray(d.velocities, dtype=np.float64)


def clip_windows(w: DroneWindows, p: FloatArray, v: FloatArray, pin: int) -> DroneWindows:
    """`w` with waypoints 0..pin fixed to (p, v) and the windows and legs clipped to pin."""
    wins = tuple(dataclasses.replace(x, ka=max(x.ka, pin)) for x in w.windows if x.kb >= pin)
    here: Vec3 = (float(p[pin][0]), float(p[pin][1]), float(p[pin][2]))
    legs = []
    for leg in w.legs:
        if leg.kb <= pin:
            continue
        if leg.ka < pin:
            leg = dataclasses.replace(leg, a=here, ka=pin)
        legs.append(leg)
    rows: tuple[Vec3, ...] = tuple((float(a), float(b), float(c)) for a, b, c in p[: pin + 1])
    vrows: tuple[Vec3, ...] = tuple((float(a), float(b), float(c)) for a, b, c in v[: pin + 1])
    at_rest = bool(np.all(np.abs(v[pin]) <= REST_SPEED))
    parked: list[tuple[int, int, Vec3]] = []
    for ka, kb, point in w.parked:
        if kb <= pin:
            continue
        if ka > pin:
            parked.append((ka, kb, point))
        elif at_rest:  # on the ground at the pin: it stays where it is
            parked.append((pin, kb, here))
    if w.idle and w.pinned_until > pin and at_rest:
        parked.append((pin, w.pinned_until, here))  # a drone with no sortie stays put
    return DroneWindows(
        w.drone, rows[-1], pin, wins, tuple(legs), prefix=(rows, vrows), parked=tuple(parked)
    )


def _guess(
    mission: Mission, w: DroneWindows, p0: FloatArray, v0: FloatArray, pin: int
) -> tuple[FloatArray, FloatArray]:
    """The plan-following guess after the pin, the base before it (dynamics from the pin)."""
    n = n_periods(mission.timing)
    p, _ = drone_guess(mission, w, n, obstacle_set(mission))
    p[: pin + 1] = p0[: pin + 1]
    v = np.zeros_like(p)
    v[: pin + 1] = v0[: pin + 1]
    period = mission.timing.period
    for k in range(pin + 1, n + 1):
        d = p[k] - p[k - 1] - period * v[k - 1]
        v[k] = v[k - 1] + VELOCITY_GAIN * d / period
    return p, v


def _solve(
    mission: Mission,
    plan: Plan,
    base: Mapping[str, tuple[FloatArray, FloatArray]],
    pins: Mapping[str, int],
    settings: TrajectorySettings,
) -> tuple[GroupSolution | None, dict[str, tuple[FloatArray, FloatArray]]]:
    clauses = nlp_clauses(lower_scheduled(mission, plan), mission.timing)
    windows = all_windows(mission, plan, clauses)
    group = tuple(sorted(pins))
    clipped = dict(windows)
    start: dict[str, tuple[FloatArray, FloatArray]] = {}
    for d in group:
        p0, v0 = base[d]
        clipped[d] = clip_windows(windows[d], p0, v0, pins[d])
        start[d] = _guess(mission, clipped[d], p0, v0, pins[d])
    state = {d: base[d] for d in base}
    if not group:
        return None, state
    eps = mission.safety.epsilon
    if len(group) > 1:
        # one drone at a time against the others (the re-solved ones as solved so far, or
        # their guess along the new plan)
        state.update(start)
        sols: list[GroupSolution] = []
        for d in group:
            constant = {o: dense_positions(mission, *state[o]) for o in sorted(state) if o != d}
            sol = solve_refined(mission, clipped, clauses, (d,), {d: start[d]}, constant, settings)
            state[d] = (sol.positions[d], sol.velocities[d])
            sols.append(sol)
        worst = min(sols, key=lambda x: (x.report.success, x.rho))  # a failure first
        dense = {o: dense_positions(mission, *state[o]) for o in sorted(state)}
        clash = [p for p in conflicts(clauses, dense, eps) if p[0] in pins or p[1] in pins]
        if not clash and worst.report.success and worst.rho >= eps:
            return worst, state
        start = {d: state[d] for d in group}
        state.update({d: base[d] for d in group})
    constant = {d: dense_positions(mission, *base[d]) for d in sorted(base) if d not in pins}
    sol = solve_refined(mission, clipped, clauses, group, start, constant, settings)
    state.update({d: (sol.positions[d], sol.velocities[d]) for d in group})
    return sol, state


def optimise_with_prefix(
    mission: Mission,
    plan: Plan,
    base: Trajectory,
    pins: Mapping[str, int],
    *,
    fallback_pin: Mapping[str, int] | None = None,
    settings: TrajectorySettings | None = None,
) -> Trajectory:
    """Re-solve the drones of `pins` (drone → last kept waypoint index) after their pins,
    one at a time, then jointly if they miss ε or conflict, against the others held at
    `base`; when that misses ε and `fallback_pin` is
    given, re-solve every drone of `fallback_pin` jointly instead. The result is returned
    whatever its robustness: the caller verifies it."""
    settings = settings or TrajectorySettings()
    arrays = {d.drone: _arrays(d) for d in base.drones}
    sol, state = _solve(mission, plan, arrays, pins, settings)
    ok = sol is None or (sol.report.success and sol.rho >= mission.safety.epsilon)
    reports = [sol.report] if sol is not None else []
    if not ok and fallback_pin:
        sol2, state2 = _solve(mission, plan, arrays, fallback_pin, settings)
        assert sol2 is not None
        reports.append(sol2.report)
        if sol2.report.success and (sol is None or sol2.rho > sol.rho):
            state = state2
    return Trajectory(
        mission=mission.name,
        period=base.period,
        drones=tuple(drone_ir(d, *state[d]) for d in sorted(state)),
        formulation=base.formulation,
        reports=tuple(base.reports) + tuple(reports),
    )
