"""The exact (epigraph) trajectory NLP of a group of drones, solved with IPOPT.

Input: the mission, every drone's `DroneWindows`, a start point (positions and velocities
[N+1, 3] per drone), the free drones of this group, and the dense positions of the drones held
constant. Output: `GroupSolution` — waypoints of the free drones, ρ, IPOPT's report and the
labels of the tightest margins (what limits ρ; named in MC404).

    maximise   ρ − w·∫|a|² dt
    subject to v_k = v_{k−1} + (15/8)·δ_k/T,  |δ_k| ≤ a_max·T²·√3/5,  |v_k| ≤ v_max (exact:
               the velocity is monotone on a segment), pads pinned before take-off,
               ρ ≤ inside margins of the target/station box during its window and of the
               workspace faces (NLP samples, tightened by a_max·h²/8 so that the continuous
               primitive keeps the margin), ρ ≤ the fixed face margin of nearby obstacles and
               ρ ≤ |p_a − p_b| − Γ for nearby pairs (dense samples).

ρ is free below (bounded by −ρ_cap), so the problem is feasible whenever the dynamics are,
and ρ* < ε names the bottleneck instead of an opaque infeasibility.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Box, Mission, Vec3
from missionc.ir.solid import outside_margin, rotation
from missionc.ir.stl import OutBox
from missionc.ir.trajectory import SolverReport
from missionc.trajectory.box_windows import BoxWindow, DroneWindows, fixed_waypoints, parked_samples
from missionc.trajectory.clauses import NlpClauses
from missionc.trajectory.layout import Layout, Rows
from missionc.trajectory.requirements import add_requirement_rows
from missionc.trajectory.terms import Terms
from missionc.vehicle.autopilot_path import autopilot_margin
from missionc.vehicle.primitives import ENERGY_GAIN, VELOCITY_GAIN, delta_bound

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

RHO_CAP = 10.0
MU_STRATEGY = "monotone"
INF = np.inf


@dataclass(frozen=True, slots=True)
class GroupSolution:
    drones: tuple[str, ...]
    positions: dict[str, FloatArray]
    velocities: dict[str, FloatArray]
    rho: float
    report: SolverReport
    bottleneck: tuple[str, ...]
    seconds: float


def _box_rows(
    rows: Rows,
    lay: Layout,
    g: int,
    idx: IntArray,
    lo: FloatArray,
    hi: FloatArray,
    tight: FloatArray,
    label: str | IntArray,
    faces: NDArray[np.bool_] | None = None,
) -> None:
    """ρ ≤ p_j − lo_j − t_j and ρ ≤ hi_j − p_j − t_j at samples idx (optionally per face)."""
    for j in range(3):
        for side in (0, 1):
            sel = idx if faces is None else idx[faces[:, 2 * j + side]]
            if sel.size == 0:
                continue
            lab = label if isinstance(label, str) else label[faces[:, 2 * j + side]]  # type: ignore[index]
            cols, vals = lay.sample_rows(g, sel, np.full(sel.size, j))
            cols = np.concatenate([cols, np.full((sel.size, 1), lay.rho)], axis=1)
            if side == 0:  # p − ρ ≥ lo + t
                vals = np.concatenate([vals, -np.ones((sel.size, 1))], axis=1)
                rows.add(cols, vals, lo[j] + tight[j], INF, lab)
            else:  # p + ρ ≤ hi − t
                vals = np.concatenate([vals, np.ones((sel.size, 1))], axis=1)
                rows.add(cols, vals, -INF, hi[j] - tight[j], lab)


def _hard_box_rows(
    rows: Rows,
    lay: Layout,
    g: int,
    win: BoxWindow,
    pinned_to: int,
    still: NDArray[np.bool_],
    name: str,
) -> None:
    """lo ≤ p ≤ hi at every dense sample of a hard window after the pinned ones and off the
    parked ones (no ρ)."""
    idx = np.arange(win.ka * lay.per, win.kb * lay.per + 1)
    idx = idx[(idx > pinned_to) & ~still[idx]]
    label = f"{win.name} column of `{name}` (sortie {win.sortie})"
    for j in range(3):
        lo, hi = win.box.lo[j], win.box.hi[j]
        if not (math.isfinite(lo) or math.isfinite(hi)) or idx.size == 0:
            continue
        cols, vals = lay.sample_rows(g, idx, np.full(idx.size, j))
        rows.add(cols, vals, lo, hi, label)


def _inside_by(lo: Vec3, hi: Vec3, outer_lo: Vec3, outer_hi: Vec3, by: float) -> bool:
    """True when box [lo, hi] lies inside [outer_lo, outer_hi] shrunk by `by` on every face."""
    return all(a >= b + by for a, b in zip(lo, outer_lo, strict=True)) and all(
        a <= b - by for a, b in zip(hi, outer_hi, strict=True)
    )


def _const_box(p: FloatArray, lo: FloatArray, hi: FloatArray) -> float:
    """Inside margin of fixed points (one [3] or several [M, 3]) in a box (the smallest)."""
    return float(min(np.min(p - lo), np.min(hi - p)))


@dataclass(frozen=True, slots=True)
class _DroneRows:
    """What every row of one drone of the group needs: its columns (g), the dense samples
    pinned at the pad (0..pinned_to) and parked (`still`, at `still_pos`), the tightening
    a_max·h²/8 between NLP samples and the autopilot margin `tol`."""

    rows: Rows
    lay: Layout
    g: int
    name: str
    stride: int
    pinned_to: int
    pad: FloatArray
    still: NDArray[np.bool_]
    still_pos: FloatArray
    tight: FloatArray
    tol: float


def _dynamics_rows(d: _DroneRows, a_max: FloatArray, ks: IntArray) -> None:
    """v_k = v_{k−1} + (15/8)·δ_k/T and |δ_k| ≤ a_max·T²·√3/5 on the free segments ks."""
    lay, T = d.lay, d.lay.period
    for j in range(3):
        jj = np.full(ks.size, j)
        pk, pk1 = lay.pcol(d.g, ks, jj), lay.pcol(d.g, ks - 1, jj)
        vk, vk1 = lay.vcol(d.g, ks, jj), lay.vcol(d.g, ks - 1, jj)
        gain = VELOCITY_GAIN / T
        cols = np.stack([vk, vk1, pk, pk1], axis=1)
        vals = np.tile([1.0, -1.0 + VELOCITY_GAIN, -gain, gain], (ks.size, 1))
        d.rows.add(cols, vals, 0.0, 0.0, f"dynamics of `{d.name}`")
        bound = float(delta_bound(a_max[j], T))
        d.rows.add(
            np.stack([pk, pk1, vk1], axis=1),
            np.tile([1.0, -1.0, -T], (ks.size, 1)),
            -bound,
            bound,
            f"acceleration limit of `{d.name}`",
        )


def _window_rows(d: _DroneRows, w: DroneWindows, workspace: Box) -> NDArray[np.bool_]:
    """Hard rows of the columns, ρ rows of the holds (constants where pinned or parked);
    returns the NLP samples inside a hold whose box lies inside the workspace (less tol)."""
    rows, lay, per, T = d.rows, d.lay, d.lay.per, d.lay.period
    covered = np.zeros(lay.n * per // d.stride + 1, dtype=bool)
    for win in w.windows:
        lo, hi = np.asarray(win.box.lo), np.asarray(win.box.hi)
        if win.hard:
            _hard_box_rows(rows, lay, d.g, win, d.pinned_to, d.still, d.name)
            continue
        idx = np.arange(win.ka * per, win.kb * per + 1, d.stride)
        if _inside_by(win.box.lo, win.box.hi, workspace.lo, workspace.hi, d.tol):
            covered[idx // d.stride] = True
        if idx.size and idx[0] <= d.pinned_to:
            rows.rho_ub = min(rows.rho_ub, _const_box(d.pad, lo, hi))
            idx = idx[idx > d.pinned_to]
        if d.still[idx].any():  # parked samples: constant margins
            rows.rho_ub = min(rows.rho_ub, _const_box(d.still_pos[idx[d.still[idx]]], lo, hi))
            idx = idx[~d.still[idx]]
        label = f"{win.kind} `{win.name}` held by `{d.name}` (sortie {win.sortie}) over " + (
            f"[{win.ka * T:g}, {win.kb * T:g}] s"
        )
        _box_rows(rows, lay, d.g, idx, lo, hi, d.tight, label)
    return covered


def _workspace_rows(
    d: _DroneRows, workspace: Box, ws_mask: NDArray[np.bool_], covered: NDArray[np.bool_]
) -> None:
    """ρ ≤ the inside margin (less tol) of the workspace faces the drone comes near, at the
    NLP samples no hold covers (constants where pinned or parked)."""
    rows, lay = d.rows, d.lay
    idx_all = np.arange(0, lay.n * lay.per + 1, d.stride)
    ws_lo, ws_hi = np.asarray(workspace.lo) + d.tol, np.asarray(workspace.hi) - d.tol
    rows.rho_ub = min(rows.rho_ub, _const_box(d.pad, ws_lo, ws_hi))
    keep = ws_mask.any(axis=1) & ~covered & (idx_all > d.pinned_to)
    parked_ws = keep & d.still[idx_all]
    if parked_ws.any():
        rows.rho_ub = min(rows.rho_ub, _const_box(d.still_pos[idx_all[parked_ws]], ws_lo, ws_hi))
        keep &= ~d.still[idx_all]
    lab = rows.label_id(f"workspace of `{d.name}`")
    labels = np.full(int(keep.sum()), lab)
    _box_rows(rows, lay, d.g, idx_all[keep], ws_lo, ws_hi, d.tight, labels, ws_mask[keep])


def _obstacle_rows(d: _DroneRows, obs: OutBox, faces: IntArray) -> None:
    """ρ ≤ the outside margin (less tol) of the chosen face of `obs` (its exact solid) at the
    dense samples near it (constants where pinned or parked): on the lower face of axis a,
    a·p + ρ ≤ lo − tol; on the upper face, a·p − ρ ≥ hi + tol."""
    rows, lay = d.rows, d.lay
    solid = obs.exact
    idx = np.flatnonzero(faces >= 0)
    if idx.size and idx[0] <= d.pinned_to:
        rows.rho_ub = min(rows.rho_ub, float(outside_margin(solid, d.pad[None, :])[0]) - d.tol)
        idx = idx[idx > d.pinned_to]
    if d.still[idx].any():
        out_m = outside_margin(solid, d.still_pos[idx[d.still[idx]]])
        rows.rho_ub = min(rows.rho_ub, float(out_m.min()) - d.tol)
        idx = idx[~d.still[idx]]
    if idx.size == 0:
        return
    f = faces[idx]
    axis, side = f // 2, f % 2
    rot = rotation(solid)[axis]  # [M, 3]: the face's axis a at each sample
    parts_c, parts_v = [], []
    for j in range(3):
        if not rot[:, j].any():
            continue
        cols_j, vals_j = lay.sample_rows(d.g, idx, np.full(idx.size, j))
        parts_c.append(cols_j)
        parts_v.append(vals_j * rot[:, j : j + 1])
    cols = np.concatenate([*parts_c, np.full((idx.size, 1), lay.rho)], axis=1)
    sign = np.where(side == 0, 1.0, -1.0)  # lo side: a·p + ρ ≤ lo; hi side: a·p − ρ ≥ hi
    vals = np.concatenate([*parts_v, sign[:, None]], axis=1)
    lo = np.asarray(solid.lo)[axis] - d.tol
    hi = np.asarray(solid.hi)[axis] + d.tol
    lb = np.where(side == 0, -INF, hi)
    ub = np.where(side == 0, lo, INF)
    rows.add(cols, vals, lb, ub, f"clearance of `{d.name}` from obstacle `{obs.region}`")


def build_rows(
    mission: Mission,
    lay: Layout,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    terms: Terms,
    nlp_stride: int,
) -> Rows:
    """Every linear row of the group: dynamics, acceleration, windows, workspace, obstacles
    (drone by drone), then the requirements."""
    T, n, per = lay.period, lay.n, lay.per
    rows = Rows()
    for g, name in enumerate(lay.drones):
        drone, w = mission.drone(name), windows[name]
        a_max, ks = np.asarray(drone.a_max), np.arange(max(w.pinned_until, 0) + 1, n + 1)
        fixed = fixed_waypoints(w, n)
        ks = ks[~(fixed[ks] & fixed[ks - 1])]  # a segment between two parked waypoints is fixed
        still, still_pos = parked_samples(w, n, per)
        h = T / (per // nlp_stride)
        d = _DroneRows(
            rows,
            lay,
            g,
            name,
            nlp_stride,
            max(w.pinned_until, 0) * per,  # dense samples 0..pinned_to sit on the pad
            np.asarray(w.pad),
            still,
            still_pos,
            a_max * h * h / 8.0,
            autopilot_margin(mission),  # room for the autopilot's straight legs
        )
        _dynamics_rows(d, a_max, ks)
        covered = _window_rows(d, w, clauses.workspace[name])
        ws_mask = terms.workspace.get(name)
        if ws_mask is not None and ws_mask.any():
            _workspace_rows(d, clauses.workspace[name], ws_mask, covered)
        for q, faces in sorted(terms.obstacles.get(name, {}).items()):
            _obstacle_rows(d, clauses.obstacles[name][q], faces)
    add_requirement_rows(clauses.requirements, mission, lay, rows, nlp_stride)
    return rows


def _sparse(rows: Rows, nx: int) -> tuple[ca.DM, FloatArray, FloatArray, IntArray]:
    r, c, v, lb, ub, lab = rows.triplets()
    return ca.DM.triplet(r.tolist(), c.tolist(), v.tolist(), rows.count, nx), lb, ub, lab


@dataclass
class _Separation:
    """The separation rows of a group: |p_a − p_b| − ρ ≥ Γ + 2·tol at the masked samples
    (expanded SX), and the bound on ρ from pairs that are both still (a constant gap)."""

    parts: list[Any] = field(default_factory=list)
    lbg: list[FloatArray] = field(default_factory=list)
    ubg: list[FloatArray] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    sizes: list[int] = field(default_factory=list)
    rho_ub: float = INF


def _separation(
    mission: Mission,
    lay: Layout,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    constant: Mapping[str, FloatArray],
    terms: Terms,
    x: Any,
) -> _Separation:
    """The separation terms of every pair the group carries (`terms.pairs`)."""
    tol = autopilot_margin(mission)  # room for the autopilot's straight legs
    out = _Separation()
    col = {d: i for i, d in enumerate(lay.drones)}
    parked = {d: parked_samples(windows[d], lay.n, lay.per) for d in lay.drones}
    for (a, b), mask in sorted(terms.pairs.items()):
        radius = clauses.radius(a, b)
        assert radius is not None, "a pair term without a separation clause"
        gamma = radius + 2.0 * tol
        idx = np.flatnonzero(mask)
        # both drones still (a parked, b parked or held constant): a constant distance
        pa, pa_pos = parked[a]
        pb, pb_pos = parked[b] if b in col else (np.ones_like(pa), constant[b])
        both = pa[idx] & pb[idx]
        if both.any():
            i_c = idx[both]
            gap = np.linalg.norm(pa_pos[i_c] - pb_pos[i_c], axis=1).min()
            out.rho_ub = min(out.rho_ub, float(gap) - gamma)
            idx = idx[~both]
        if idx.size == 0:
            continue
        diffs = [_pair_difference(lay, col, constant, a, b, idx, j, x) for j in range(3)]
        dist = ca.sqrt(diffs[0] ** 2 + diffs[1] ** 2 + diffs[2] ** 2 + 1e-8)
        out.parts.append(dist - x[lay.rho])
        out.lbg.append(np.full(idx.size, gamma))
        out.ubg.append(np.full(idx.size, INF))
        out.labels.append(f"separation of `{a}` and `{b}`")
        out.sizes.append(idx.size)
    return out


def _pair_difference(
    lay: Layout,
    col: Mapping[str, int],
    constant: Mapping[str, FloatArray],
    a: str,
    b: str,
    idx: IntArray,
    j: int,
    x: Any,
) -> Any:
    """p_a − p_b on axis j at the dense samples idx (b free in the group, or held constant)."""
    ca_, va = lay.sample_rows(col[a], idx, np.full(idx.size, j))
    ra = np.repeat(np.arange(idx.size), 3)
    m_a = ca.DM.triplet(ra.tolist(), ca_.ravel().tolist(), va.ravel().tolist(), idx.size, lay.nx)
    if b in col:
        cb, vb = lay.sample_rows(col[b], idx, np.full(idx.size, j))
        m_b = ca.DM.triplet(ra.tolist(), cb.ravel().tolist(), vb.ravel().tolist(), idx.size, lay.nx)
        return ca.mtimes(m_a - m_b, x)
    return ca.mtimes(m_a, x) - ca.DM(constant[b][idx, j])


@dataclass(frozen=True, slots=True)
class _Variables:
    """Bounds and start of the NLP's variables, and δ = D x (the energy's linear map)."""

    lbx: FloatArray
    ubx: FloatArray
    x0: FloatArray
    d_mat: Any


def _pin(lbx: FloatArray, ubx: FloatArray, x0: FloatArray, cols: IntArray, value: Any) -> None:
    lbx[cols] = ubx[cols] = x0[cols] = value


def _variables(
    mission: Mission,
    lay: Layout,
    windows: Mapping[str, DroneWindows],
    start: Mapping[str, tuple[FloatArray, FloatArray]],
) -> _Variables:
    """|v| ≤ v_max, the pinned start (pad or prefix), zero velocity at the target holds
    (the autopilot hovers still there), the parked waypoints, and the start point."""
    T, n = lay.period, lay.n
    lbx = np.full(lay.nx, -INF)
    ubx = np.full(lay.nx, INF)
    x0 = np.zeros(lay.nx)
    d_rows: list[IntArray] = []
    d_cols: list[IntArray] = []
    d_vals: list[FloatArray] = []
    n_d = 0
    axes = np.arange(3)[None, :]
    for g, d in enumerate(lay.drones):
        drone, win = mission.drone(d), windows[d]
        p0, v0 = start[d]
        lay.pack(x0, g, p0, v0)
        vmax = np.asarray(drone.v_max)
        vcols = lay.vcol(g, np.arange(n + 1)[:, None], axes)
        lbx[vcols], ubx[vcols] = -vmax, vmax
        k_pin = max(win.pinned_until, 0)
        kp = np.arange(k_pin + 1)[:, None]
        pc, vc = lay.pcol(g, kp, axes), lay.vcol(g, kp, axes)
        if win.prefix is None:
            _pin(lbx, ubx, x0, pc, np.asarray(win.pad)[None, :])
            _pin(lbx, ubx, x0, vc, 0.0)
        else:
            _pin(lbx, ubx, x0, pc, np.asarray(win.prefix[0])[: k_pin + 1])
            _pin(lbx, ubx, x0, vc, np.asarray(win.prefix[1])[: k_pin + 1])
        for hold in win.windows:  # the autopilot hovers still at a target: zero velocity at
            if hold.kind == "target":  # the hold's waypoints makes the primitives stand still
                kq = np.arange(max(hold.ka, k_pin + 1), hold.kb + 1)[:, None]
                vq = lay.vcol(g, kq, axes)
                lbx[vq] = ubx[vq] = 0.0
        for ka, kb, spot in win.parked:  # on the ground between sorties and after the last
            kq = np.arange(ka, kb + 1)[:, None]
            _pin(lbx, ubx, x0, lay.pcol(g, kq, axes), np.asarray(spot)[None, :])
            _pin(lbx, ubx, x0, lay.vcol(g, kq, axes), 0.0)
        ks = np.repeat(np.arange(k_pin + 1, n + 1), 3)
        js = np.tile(np.arange(3), n - k_pin)
        m = ks.size
        r = np.arange(n_d, n_d + m)
        d_rows += [r, r, r]
        d_cols += [lay.pcol(g, ks, js), lay.pcol(g, ks - 1, js), lay.vcol(g, ks - 1, js)]
        d_vals += [np.ones(m), -np.ones(m), np.full(m, -T)]
        n_d += m
    d_mat = ca.DM.triplet(
        np.concatenate(d_rows).tolist() if d_rows else [],
        np.concatenate(d_cols).tolist() if d_cols else [],
        np.concatenate(d_vals).tolist() if d_vals else [],
        n_d,
        lay.nx,
    )
    return _Variables(lbx, ubx, np.clip(x0, lbx, ubx), d_mat)


def _ipopt_options(mission: Mission, hessian: str, max_seconds: float | None) -> dict[str, Any]:
    opts: dict[str, Any] = {
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "print_time": False,
        "ipopt.tol": mission.solver.nlp_tol,
        "ipopt.acceptable_tol": 1e-4,
        "ipopt.max_iter": mission.solver.nlp_max_iter,
        "ipopt.linear_solver": "mumps",
        "ipopt.mu_strategy": MU_STRATEGY,
        "ipopt.hessian_approximation": hessian,
    }
    if max_seconds is not None:
        opts["ipopt.max_cpu_time"] = max_seconds
    return opts


def _tightest(
    rows: Rows, lab: IntArray, sep: _Separation, slack_all: FloatArray, has_rho: NDArray[np.bool_]
) -> tuple[str, ...]:
    """The labels of the (up to three) tightest margins that bound ρ at the solution."""
    labels = list(rows.labels) + sep.labels
    label_of = np.concatenate(
        [lab] + [np.full(s, len(rows.labels) + i) for i, s in enumerate(sep.sizes)]
    ).astype(np.int64)
    order = np.argsort(np.where(has_rho, slack_all, INF), kind="stable")
    tight_labels: list[str] = []
    for r in order[:200]:
        if not has_rho[r] or (slack_all[r] > 1e-4 and tight_labels):
            break
        text = labels[label_of[r]]
        if text not in tight_labels:
            tight_labels.append(text)
        if len(tight_labels) >= 3:
            break
    return tuple(tight_labels)


def solver_name(mission: Mission, drones: tuple[str, ...]) -> str:
    """CasADi's name for the NLP of `drones`, made of their indices in the mission: a CasADi
    name is an identifier without `__`, and a drone's name need not be one (`d__2`)."""
    index = {d.name: i for i, d in enumerate(mission.drones)}
    return "nlp_" + "_".join(str(index[d]) for d in drones)


def solve_group(
    mission: Mission,
    lay: Layout,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    start: Mapping[str, tuple[FloatArray, FloatArray]],
    constant: Mapping[str, FloatArray],
    terms: Terms,
    nlp_stride: int,
    name: str,
    hessian: str = "exact",
    max_seconds: float | None = None,
) -> GroupSolution:
    """Build and solve the epigraph NLP of the drones in `lay` (see the module docstring)."""
    import time

    t0 = time.perf_counter()
    T = lay.period
    rows = build_rows(mission, lay, windows, clauses, terms, nlp_stride)
    a_lin, lbl, ubl, lab = _sparse(rows, lay.nx)
    x = ca.SX.sym("x", lay.nx)
    sep = _separation(mission, lay, windows, clauses, constant, terms, x)
    var = _variables(mission, lay, windows, start)
    lbx, ubx, x0 = var.lbx, var.ubx, var.x0
    ubx[lay.rho] = min(RHO_CAP, rows.rho_ub, sep.rho_ub)
    lbx[lay.rho] = min(-RHO_CAP, ubx[lay.rho])
    # MX graph: the linear rows and the energy are sparse products (their derivatives are
    # constant matrices); only the separation terms are expanded SX.
    xm = ca.MX.sym("x", lay.nx)
    g_m = [ca.mtimes(a_lin, xm)]
    if sep.parts:
        sep_fun = ca.Function("sep", [x], [ca.vertcat(*sep.parts)])
        g_m.append(sep_fun(xm))
    g_all = ca.vertcat(*g_m)
    lbg_all, ubg_all = np.concatenate([lbl, *sep.lbg]), np.concatenate([ubl, *sep.ubg])
    gfun = ca.Function("g", [xm], [g_all])
    # start ρ at the smallest margin of the start point (a feasible value for ρ's rows)
    x0[lay.rho] = 0.0
    g0 = np.asarray(gfun(x0)).ravel()
    has_rho = np.zeros(g0.size, dtype=bool)
    r_idx, c_idx, _, _, _, _ = rows.triplets()
    has_rho[np.unique(r_idx[c_idx == lay.rho])] = True
    has_rho[rows.count :] = True
    slack = np.minimum(g0 - lbg_all, ubg_all - g0)[has_rho]
    x0[lay.rho] = float(np.clip(slack.min() if slack.size else 0.0, -RHO_CAP, ubx[lay.rho]))
    reg = max(mission.objective.energy_weight, 1e-6)
    f = -xm[lay.rho] + reg * ENERGY_GAIN / T**3 * ca.sumsqr(ca.mtimes(var.d_mat, xm))
    opts = _ipopt_options(mission, hessian, max_seconds)
    solver = ca.nlpsol(
        solver_name(mission, lay.drones), "ipopt", {"x": xm, "f": f, "g": g_all}, opts
    )
    sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg_all, ubg=ubg_all)
    stats = solver.stats()
    xs = np.asarray(sol["x"]).ravel()
    gs = np.asarray(sol["g"]).ravel()
    tight = _tightest(rows, lab, sep, np.minimum(gs - lbg_all, ubg_all - gs), has_rho)
    pos = {d: lay.unpack(xs, g)[0].copy() for g, d in enumerate(lay.drones)}
    vel = {d: lay.unpack(xs, g)[1].copy() for g, d in enumerate(lay.drones)}
    report = SolverReport(
        name=name,
        status=str(stats.get("return_status", "unknown")),
        success=bool(stats.get("success", False)),
        iterations=int(stats.get("iter_count", -1)),
        objective=float(np.asarray(sol["f"]).ravel()[0]),
    )
    return GroupSolution(
        lay.drones, pos, vel, float(xs[lay.rho]), report, tight, time.perf_counter() - t0
    )
