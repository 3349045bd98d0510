"""SMOOTH formulation (the paper's eq. 3): maximise the smooth robustness of the scheduled φ.

Input: Mission IR, Plan IR. Output: Trajectory IR and the stage log. One NLP over every drone
with sorties (idle drones enter as constants):

    maximise   ρ − w·∫|a|² dt
    subject to the primitive's dynamics, |δ| ≤ a_max·T²·√3/5, |v| ≤ v_max, pads pinned
               before take-off, ρ ≤ ρ̃(lower_scheduled(mission, plan))

where ρ̃ is the STL core's CasADi smooth robustness (log-sum-exp, constants C from the
mission) on the NLP samples (every T/`nlp_samples_per_period`) of the clauses that involve a
drone of the NLP (clauses on idle drones alone are constants). Limited-memory Hessian.

The paper's constraint ρ̃ ≥ ε is replaced by a check of the exact robustness of the optimum:
the log-sum-exp soft-min under-estimates a min over n equal terms by up to log(n)/C, which
over a hold window (n ≈ 13 samples × 6 faces, C = 10: 0.44 m) exceeds the half-size of a
0.6 m target box, so ρ̃ ≥ ε would be infeasible although the exact robustness is 0.3 m.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.mission import Formulation, Mission
from missionc.ir.plan import Plan
from missionc.ir.stl import Spec
from missionc.ir.trajectory import SolverReport, Trajectory
from missionc.stl.lower import lower_scheduled
from missionc.stl.signals import finish_time, payload_signal
from missionc.stl.smooth_robustness import SmoothOptions, casadi_robustness, smooth_clauses
from missionc.trajectory.box_windows import DroneWindows, all_windows
from missionc.trajectory.clauses import nlp_clauses
from missionc.trajectory.epigraph import RHO_CAP, GroupSolution, build_rows
from missionc.trajectory.guess import drone_guess, obstacle_set
from missionc.trajectory.layout import Layout
from missionc.trajectory.settings import StageLog, TrajectorySettings, nlp_stride
from missionc.trajectory.solution import drone_ir
from missionc.trajectory.terms import Terms
from missionc.vehicle.clock import n_periods, samples_per_period
from missionc.vehicle.primitives import ENERGY_GAIN, sample_arrays, sampling_matrices

FloatArray = NDArray[np.float64]


def optimise_smooth(
    mission: Mission, plan: Plan, settings: TrajectorySettings
) -> tuple[Trajectory, StageLog]:
    """Plan IR → Trajectory IR with the smooth formulation (see the module docstring)."""
    t0 = time.perf_counter()
    timing = mission.timing
    T, n = timing.period, n_periods(mission.timing)
    per = samples_per_period(T, timing.sample_period)
    stride = nlp_stride(mission, settings)
    full_spec = lower_scheduled(mission, plan)
    clauses = nlp_clauses(full_spec, timing)
    windows = all_windows(mission, plan, clauses)
    obs = obstacle_set(mission)
    guess = {d: drone_guess(mission, w, n, obs) for d, w in sorted(windows.items())}
    free = tuple(d for d in sorted(windows) if not windows[d].idle)
    lay = Layout(free, n, per, T)
    bare = {d: dataclasses.replace(w, windows=()) for d, w in windows.items()}
    rows = build_rows(mission, lay, bare, clauses, Terms(), stride)
    r, c, v, lbl, ubl, _ = rows.triplets()
    a_lin = ca.DM.triplet(r.tolist(), c.tolist(), v.tolist(), rows.count, lay.nx)
    x = ca.SX.sym("x", lay.nx)
    m_s = ca.DM(sampling_matrices(n, per, T, stride))
    times = np.arange(m_s.shape[0], dtype=np.float64) * (T * stride / per)
    positions, lbx, ubx, x0, energy = _free_drones(mission, lay, windows, guess, x, m_s)
    for d in sorted(windows):
        if d not in free:
            dense = sample_arrays(*guess[d], T, timing.sample_period)[1]
            positions[d] = ca.SX(ca.DM(dense[::stride]))
    spec = _involving(full_spec, free)
    opts_s = SmoothOptions.from_mission(mission.smoothing)
    payload = {d: payload_signal(mission, plan, d, times) for d in sorted(windows)}
    finish = {d: finish_time(plan, d) for d in sorted(windows)}
    rho_s = casadi_robustness(spec, positions, times, payload, finish, options=opts_s)
    x0 = np.clip(x0, lbx, ubx)
    lbx[lay.rho], ubx[lay.rho] = -RHO_CAP, RHO_CAP
    f_rho = ca.Function("rho", [x], [rho_s])
    x0[lay.rho] = float(np.clip(float(f_rho(x0)), -RHO_CAP, RHO_CAP)) - 1e-3
    g_all = ca.vertcat(ca.mtimes(a_lin, x), rho_s - x[lay.rho])
    lbg = np.concatenate([lbl, [0.0]])
    ubg = np.concatenate([ubl, [np.inf]])
    w = max(mission.objective.energy_weight, 1e-6)
    opts = _ipopt_options(mission, settings)
    solver = ca.nlpsol("smooth", "ipopt", {"x": x, "f": -x[lay.rho] + w * energy, "g": g_all}, opts)
    sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    stats = solver.stats()
    xs = np.asarray(sol["x"]).ravel()
    rho = float(xs[lay.rho])
    report = SolverReport(
        "smooth",
        str(stats.get("return_status", "unknown")),
        bool(stats.get("success", False)),
        int(stats.get("iter_count", -1)),
        float(np.asarray(sol["f"]).ravel()[0]),
    )
    state = {d: guess[d] for d in windows}
    for g, d in enumerate(free):
        state[d] = lay.unpack(xs, g)
    worst = _worst_clauses(spec, positions, x, xs, times, payload, finish, opts_s)
    group = GroupSolution(
        free,
        {d: state[d][0] for d in free},
        {d: state[d][1] for d in free},
        rho,
        report,
        worst,
        time.perf_counter() - t0,
    )
    _require_epsilon(mission, free, report, _exact(mission, plan, full_spec, state), worst)
    trajectory = Trajectory(
        mission.name,
        T,
        tuple(drone_ir(d, *state[d]) for d in sorted(state)),
        Formulation.SMOOTH.value,
        (report,),
    )
    return trajectory, StageLog((group,), time.perf_counter() - t0)


def _involving(spec: Spec, free: tuple[str, ...]) -> Spec:
    """The clauses of `spec` that involve a drone of the NLP (the others are constants)."""
    return dataclasses.replace(
        spec,
        clauses=tuple(
            c for c in spec.clauses if c.drone is None or c.drone in free or c.peer in free
        ),
    )


def _free_drones(
    mission: Mission,
    lay: Layout,
    windows: Mapping[str, DroneWindows],
    guess: Mapping[str, tuple[FloatArray, FloatArray]],
    x: Any,
    m_s: Any,
) -> tuple[dict[str, Any], FloatArray, FloatArray, FloatArray, Any]:
    """Per free drone: its symbolic positions at the NLP samples, |v| ≤ v_max, the pad
    pinned before take-off, the guess as start; and the energy ∫|a|² dt of all of them."""
    T, n = lay.period, lay.n
    positions: dict[str, Any] = {}
    lbx, ubx, x0 = np.full(lay.nx, -np.inf), np.full(lay.nx, np.inf), np.zeros(lay.nx)
    energy = ca.SX(0)
    for g, d in enumerate(lay.drones):
        drone, win = mission.drone(d), windows[d]
        base, m = g * lay.block, 3 * (n + 1)
        pm = ca.reshape(x[base : base + m], 3, n + 1).T
        vm = ca.reshape(x[base + m : base + 2 * m], 3, n + 1).T
        positions[d] = ca.mtimes(m_s, ca.vertcat(pm, vm))
        lay.pack(x0, g, *guess[d])
        vmax = np.asarray(drone.v_max)
        vcols = lay.vcol(g, np.arange(n + 1)[:, None], np.arange(3)[None, :])
        lbx[vcols], ubx[vcols] = -vmax, vmax
        k_pin = max(win.pinned_until, 0)
        for k in range(k_pin + 1):
            pc, vc = lay.pcol(g, k, np.arange(3)), lay.vcol(g, k, np.arange(3))
            lbx[pc] = ubx[pc] = np.asarray(win.pad)
            lbx[vc] = ubx[vc] = 0.0
        dlt = pm[k_pin + 1 :, :] - pm[k_pin:-1, :] - T * vm[k_pin:-1, :]
        energy = energy + ENERGY_GAIN / T**3 * ca.sumsqr(dlt)
    return positions, lbx, ubx, x0, energy


def _ipopt_options(mission: Mission, settings: TrajectorySettings) -> dict[str, Any]:
    opts: dict[str, Any] = {
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "print_time": False,
        "ipopt.tol": mission.solver.nlp_tol,
        "ipopt.acceptable_tol": 1e-4,
        "ipopt.max_iter": mission.solver.nlp_max_iter,
        "ipopt.linear_solver": "mumps",
        "ipopt.hessian_approximation": "limited-memory",
    }
    if settings.max_seconds is not None:
        opts["ipopt.max_cpu_time"] = settings.max_seconds
    return opts


def _require_epsilon(
    mission: Mission,
    free: tuple[str, ...],
    report: SolverReport,
    exact: float,
    worst: tuple[str, ...],
) -> None:
    """MC404 when IPOPT failed or the exact robustness of the optimum is below ε."""
    eps = mission.safety.epsilon
    if report.success and exact >= eps:
        return
    why = (
        f"IPOPT returned {report.status}"
        if not report.success
        else (f"exact robustness {exact:.3f} of the smooth optimum is below ε = {eps:g}")
    )
    span = mission.drone(free[0]).span if free else mission.span
    raise MissionError(
        [
            Diagnostic(
                "MC404",
                f"smooth trajectory optimisation failed: {why}; tightest clauses: "
                + ", ".join(worst),
                span,
                hint="try `solver: {formulation: epigraph}`, more time in the plan, or ε lower",
            )
        ]
    )


def _exact(
    mission: Mission, plan: Plan, spec: Any, state: dict[str, tuple[FloatArray, FloatArray]]
) -> float:
    """Exact robustness of the scheduled spec on the dense samples of the solution."""
    from missionc.stl.robustness import evaluate
    from missionc.stl.signals import signals_from_plan

    t = mission.timing
    pos, vel = {}, {}
    times = np.zeros(1)
    for d, (p, v) in sorted(state.items()):
        times, pos[d], vel[d], _ = sample_arrays(p, v, t.period, t.sample_period)
    return float(evaluate(spec, signals_from_plan(mission, plan, times, pos, vel)).robustness)


def _worst_clauses(
    spec: Any,
    positions: dict[str, Any],
    x: Any,
    xs: FloatArray,
    times: FloatArray,
    payload: dict[str, FloatArray],
    finish: dict[str, float],
    opts: SmoothOptions,
) -> tuple[str, ...]:
    """The three clauses with the lowest smooth robustness at the solution."""
    from missionc.stl.signals import Signals
    from missionc.stl.smooth_robustness import CasadiBackend, SmoothData

    disc = Signals(times, {}, {}, payload, finish)
    vals = smooth_clauses(spec, SmoothData(positions, {}, disc), CasadiBackend(), opts)
    f = ca.Function("clauses", [x], [ca.vertcat(*[v for _, v in vals])])
    out = np.asarray(f(xs)).ravel()
    order = np.argsort(out, kind="stable")[:3]
    return tuple(f"{vals[i][0]} ({out[i]:.3f})" for i in order)
