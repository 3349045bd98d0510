"""The epigraph formulation of the trajectory stage: Plan IR → Trajectory IR, solved drone by
drone, then coupled.

Sorties are separated by refills and only the separation Γ_dis couples drones, so:
1. every drone with sorties is solved alone (idle and reserve drones, pinned at their pads,
   enter as constants), each NLP refined until no neglected term is tighter than its ρ;
2. the exact separation check (closest approach between samples) finds the pairs in
   conflict; first one drone of each pair is re-solved alone against all others held
   constant (prioritised by name: cheap single-drone NLPs); if conflicts remain after
   `sequential_rounds`, the connected groups of conflicting drones are re-solved jointly from
   their current solutions, every other drone held constant; until no conflict remains.
`TrajectorySettings.decompose = False` solves all active drones in one NLP instead.

Each NLP is a `SolveTask` (`solve_task.py`: exactly what it reads) run by a `GroupRunner`
(`parallel.py`): the single-drone solves of step 1 are independent and run side by side in
its workers; the re-solves of step 2 run one after the other, each against the drones' latest
solutions, as a serial build runs them; any of them may come from the build cache.

Failures (IPOPT not converged, or ρ* < ε) raise MissionError with MC404 naming the tightest
margins (a target or station window, an obstacle or a pair of drones), the hold or leg where
they are, and whether the geometry or the solver is at fault (`trajectory.failure`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import MissionError
from missionc.ir.mission import Formulation, Mission
from missionc.ir.plan import Plan
from missionc.ir.solid import outside_margin
from missionc.ir.trajectory import Trajectory
from missionc.stl.lower import lower_scheduled
from missionc.trajectory.box_windows import DroneWindows, all_windows, parked_samples
from missionc.trajectory.clauses import NlpClauses, nlp_clauses
from missionc.trajectory.epigraph import GroupSolution, solve_group
from missionc.trajectory.failure import failure
from missionc.trajectory.guess import drone_guess, obstacle_set
from missionc.trajectory.layout import Layout
from missionc.trajectory.parallel import GroupRunner
from missionc.trajectory.settings import StageLog, TrajectorySettings, nlp_stride
from missionc.trajectory.solution import dense_positions, drone_ir
from missionc.trajectory.solve_task import SolveTask, group_task
from missionc.trajectory.terms import Terms, update_terms
from missionc.vehicle.autopilot_path import autopilot_margin
from missionc.vehicle.clock import n_periods, samples_per_period
from missionc.vehicle.separation import closest_approach

FloatArray = NDArray[np.float64]


def _neglected_tighter(
    mission: Mission,
    clauses: NlpClauses,
    sol: GroupSolution,
    dense: Mapping[str, FloatArray],
    terms: Terms,
) -> bool:
    """True when a margin not in the NLP is below the solution's ρ (needs another round)."""
    tol = autopilot_margin(mission)
    rho = sol.rho - 1e-6
    for d in sol.drones:
        p = dense[d]
        ws = clauses.workspace[d]
        inner = np.minimum(p - np.asarray(ws.lo), np.asarray(ws.hi) - p).min(axis=1) - tol
        if inner.min() < rho:
            return True
        for q, obs in enumerate(clauses.obstacles.get(d, ())):
            clear = outside_margin(obs.exact, p) - tol
            faces = terms.obstacles.get(d, {}).get(q)
            missing = clear < rho
            if faces is not None:
                missing &= faces < 0
            if missing.any():
                return True
        for other in dense:
            radius = clauses.radius(d, other)
            if other == d or radius is None:
                continue
            gamma = radius + 2.0 * tol
            key = (d, other) if (d, other) in terms.pairs else (other, d)
            mask = terms.pairs.get(key)
            dist = np.linalg.norm(p - dense[other], axis=1) - gamma
            bad = dist < rho
            if mask is not None:
                bad &= ~mask
            if bad.any():
                return True
    return False


def solve_refined(
    mission: Mission,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    group: tuple[str, ...],
    start: Mapping[str, tuple[FloatArray, FloatArray]],
    constant: Mapping[str, FloatArray],
    settings: TrajectorySettings,
) -> GroupSolution:
    """Solve one group, adding the terms its solution comes near until none is neglected."""
    t = mission.timing
    per = samples_per_period(t.period, t.sample_period)
    lay = Layout(group, n_periods(mission.timing), per, t.period)
    stride = nlp_stride(mission, settings)
    dense = dict(constant)
    dense.update({d: dense_positions(mission, *start[d]) for d in group})
    terms = Terms()
    reference = {d: dense[d] for d in group}
    update_terms(terms, clauses, group, dense, stride, settings.nearness)
    name = "nlp_" + "_".join(group)

    def solve(cur: Mapping[str, tuple[FloatArray, FloatArray]]) -> GroupSolution:
        return solve_group(
            mission,
            lay,
            windows,
            clauses,
            cur,
            constant,
            terms,
            stride,
            name,
            settings.hessian,
            settings.max_seconds,
        )

    sol = solve(start)
    for _ in range(settings.refine_rounds):
        dense.update(
            {d: dense_positions(mission, sol.positions[d], sol.velocities[d]) for d in group}
        )
        if not _neglected_tighter(mission, clauses, sol, dense, terms):
            break
        update_terms(
            terms,
            clauses,
            group,
            dense,
            stride,
            settings.nearness,
            reference=reference,
            sample_period=t.sample_period,
        )
        sol = solve({d: (sol.positions[d], sol.velocities[d]) for d in group})
    return sol


def solve_task(task: SolveTask) -> GroupSolution:
    """The solution of one task (`solve_refined` on the task's view of the stage's inputs)."""
    return solve_refined(
        task.mission,
        task.windows,
        task.clauses,
        task.group,
        task.start,
        task.constant,
        task.settings,
    )


def conflicts(
    clauses: NlpClauses, dense: Mapping[str, FloatArray], margin: float
) -> list[tuple[str, str]]:
    """Pairs of drones whose closest approach (linear between samples) is below their
    separation (dis[a,b]) + margin."""
    names = sorted(dense)
    out = []
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            radius = clauses.radius(a, b)
            if radius is None:
                continue
            limit = radius + margin
            r = dense[a] - dense[b]
            dist, _ = closest_approach(r[:-1], r[1:])
            if dist.min() < limit:
                out.append((a, b))
    return out


def _mover(
    mission: Mission,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    dense: Mapping[str, FloatArray],
    a: str,
    b: str,
    margin: float,
    free: tuple[str, ...],
) -> str:
    """The drone of a conflicting pair to re-solve alone: the later name, unless it is parked
    (fixed on the ground) somewhere the pair comes too close and the other is not — moving
    it could not resolve that part of the conflict."""
    t = mission.timing
    per = samples_per_period(t.period, t.sample_period)
    n = n_periods(mission.timing)
    r = dense[a] - dense[b]
    dist, _ = closest_approach(r[:-1], r[1:])
    radius = clauses.radius(a, b)
    close = dist < (0.0 if radius is None else radius) + margin

    def parked(d: str) -> NDArray[np.bool_]:
        still, _pos = parked_samples(windows[d], n, per)
        return still[:-1] & still[1:]

    if b not in free:
        return a
    pa, pb = parked(a), parked(b)
    if a in free and np.any(close & pb & ~pa) and not np.any(close & pa & ~pb):
        return a
    return b


def _components(pairs: list[tuple[str, str]]) -> list[tuple[str, ...]]:
    parent: dict[str, str] = {}

    def find(x: str) -> str:
        parent.setdefault(x, x)
        while parent[x] != x:
            x = parent[x]
        return x

    for a, b in pairs:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    groups: dict[str, list[str]] = {}
    for x in sorted(parent):
        groups.setdefault(find(x), []).append(x)
    return sorted(tuple(g) for g in groups.values())


def optimise_epigraph(
    mission: Mission,
    plan: Plan,
    settings: TrajectorySettings,
    runner: GroupRunner | None = None,
) -> tuple[Trajectory, StageLog]:
    """Plan IR → Trajectory IR with the epigraph formulation (see the module docstring), with
    the log of the NLPs solved (by `runner`: in this process, without cache, by default).
    Raises MissionError (MC404) when no trajectory reaches ε."""
    t0 = time.perf_counter()
    run = runner or GroupRunner()
    n = n_periods(mission.timing)
    clauses = nlp_clauses(lower_scheduled(mission, plan), mission.timing)
    windows = all_windows(mission, plan, clauses)
    obs = obstacle_set(mission)
    guess = {d: drone_guess(mission, w, n, obs) for d, w in sorted(windows.items())}
    free = tuple(d for d in sorted(windows) if not windows[d].idle)
    idle = {d: dense_positions(mission, *guess[d]) for d in sorted(windows) if windows[d].idle}
    state = dict(guess)
    log: list[GroupSolution] = []
    best: dict[tuple[str, ...], GroupSolution] = {}
    groups = [(d,) for d in free] if settings.decompose else ([free] if free else [])
    first = [group_task(mission, windows, clauses, g, state, idle, settings) for g in groups]
    for grp, sol in zip(groups, run.solve(first, solve_task), strict=True):
        log.append(sol)
        best[grp] = sol
        state.update({d: (sol.positions[d], sol.velocities[d]) for d in grp})
    eps = mission.safety.epsilon
    if settings.decompose:
        for round_ in range(settings.conflict_rounds):
            dense = {d: dense_positions(mission, *state[d]) for d in sorted(state)}
            margin = eps + 2.0 * autopilot_margin(mission)
            bad = [p for p in conflicts(clauses, dense, margin) if p[0] in free or p[1] in free]
            if not bad:
                break
            if round_ < settings.sequential_rounds:
                # re-solve one drone of each pair (the later name) against the others held
                # constant: single-drone NLPs, much cheaper than a joint one
                groups_now: list[tuple[str, ...]] = sorted(
                    {
                        (_mover(mission, windows, clauses, dense, a, b, margin, free),)
                        for a, b in bad
                    }
                )
            else:
                groups_now = [tuple(d for d in g if d in free) for g in _components(bad)]
            for grp_free in groups_now:
                dense = {d: dense_positions(mission, *state[d]) for d in sorted(state)}
                constant = {d: dense[d] for d in dense if d not in grp_free}
                task = group_task(mission, windows, clauses, grp_free, state, constant, settings)
                (sol,) = run.solve([task], solve_task)
                log.append(sol)
                for key in [k for k in best if set(k) & set(grp_free)]:
                    del best[key]
                best[grp_free] = sol
                state.update({d: (sol.positions[d], sol.velocities[d]) for d in grp_free})
    diags = []
    for grp, sol in sorted(best.items()):
        if sol.report.success and sol.rho >= eps:
            continue
        dense = {d: dense_positions(mission, *state[d]) for d in grp}
        why = (
            f"IPOPT returned {sol.report.status}"
            if not sol.report.success
            else f"best robustness {sol.rho:.3f} m is below ε = {eps:g} m"
        )
        diags.append(failure(mission, plan, sol, dense, why))
    if diags:
        raise MissionError(diags)
    trajectory = Trajectory(
        mission=mission.name,
        period=mission.timing.period,
        drones=tuple(drone_ir(d, *state[d]) for d in sorted(state)),
        formulation=Formulation.EPIGRAPH.value,
        reports=tuple(s.report for s in log),
    )
    return trajectory, StageLog(tuple(log), time.perf_counter() - t0)
