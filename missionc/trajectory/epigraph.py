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
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Mission, Vec3
from missionc.ir.trajectory import SolverReport
from missionc.trajectory.box_windows import BoxWindow, DroneWindows, fixed_waypoints, parked_samples
from missionc.trajectory.clauses import NlpClauses
from missionc.trajectory.layout import Layout, Rows
from missionc.trajectory.requirements import add_requirement_rows
from missionc.trajectory.terms import Terms, face_margins
from missionc.vehicle.autopilot_path import autopilot_margin
from missionc.vehicle.primitives import ENERGY_GAIN, VELOCITY_GAIN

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


def build_rows(
    mission: Mission,
    lay: Layout,
    windows: Mapping[str, DroneWindows],
    clauses: NlpClauses,
    terms: Terms,
    nlp_stride: int,
) -> Rows:
    """Every linear row of the group: dynamics, acceleration, windows, workspace, obstacles."""
    T, n, per = lay.period, lay.n, lay.per
    rows = Rows()
    for g, name in enumerate(lay.drones):
        drone, w = mission.drone(name), windows[name]
        a_max, ks = np.asarray(drone.a_max), np.arange(max(w.pinned_until, 0) + 1, n + 1)
        fixed = fixed_waypoints(w, n)
        ks = ks[~(fixed[ks] & fixed[ks - 1])]  # a segment between two parked waypoints is fixed
        still, still_pos = parked_samples(w, n, per)
        h = T / (per // nlp_stride)
        tight = a_max * h * h / 8.0
        tol = autopilot_margin(mission)  # room for the autopilot's straight legs
        for j in range(3):
            jj = np.full(ks.size, j)
            pk, pk1 = lay.pcol(g, ks, jj), lay.pcol(g, ks - 1, jj)
            vk, vk1 = lay.vcol(g, ks, jj), lay.vcol(g, ks - 1, jj)
            gain = VELOCITY_GAIN / T
            cols = np.stack([vk, vk1, pk, pk1], axis=1)
            vals = np.tile([1.0, -1.0 + VELOCITY_GAIN, -gain, gain], (ks.size, 1))
            rows.add(cols, vals, 0.0, 0.0, f"dynamics of `{name}`")
            bound = a_max[j] * T * T * math.sqrt(3.0) / 5.0
            rows.add(
                np.stack([pk, pk1, vk1], axis=1),
                np.tile([1.0, -1.0, -T], (ks.size, 1)),
                -bound,
                bound,
                f"acceleration limit of `{name}`",
            )
        pinned_to = max(w.pinned_until, 0) * per  # dense samples 0..pinned_to sit on the pad
        pad = np.asarray(w.pad)
        n_nlp = n * per // nlp_stride + 1
        covered = np.zeros(n_nlp, dtype=bool)  # NLP samples inside a window box ⊂ workspace

        for win in w.windows:
            lo, hi = np.asarray(win.box.lo), np.asarray(win.box.hi)
            if win.hard:
                _hard_box_rows(rows, lay, g, win, pinned_to, still, name)
                continue
            idx = np.arange(win.ka * per, win.kb * per + 1, nlp_stride)
            if _inside_by(
                win.box.lo, win.box.hi, clauses.workspace[name].lo, clauses.workspace[name].hi, tol
            ):
                covered[idx // nlp_stride] = True
            if idx.size and idx[0] <= pinned_to:
                rows.rho_ub = min(rows.rho_ub, _const_box(pad, lo, hi))
                idx = idx[idx > pinned_to]
            if still[idx].any():  # parked samples: constant margins
                rows.rho_ub = min(rows.rho_ub, _const_box(still_pos[idx[still[idx]]], lo, hi))
                idx = idx[~still[idx]]
            label = f"{win.kind} `{win.name}` held by `{name}` (sortie {win.sortie}) over " + (
                f"[{win.ka * T:g}, {win.kb * T:g}] s"
            )
            _box_rows(rows, lay, g, idx, lo, hi, tight, label)
        ws_mask = terms.workspace.get(name)
        if ws_mask is not None and ws_mask.any():
            idx_all = np.arange(0, n * per + 1, nlp_stride)
            ws = clauses.workspace[name]
            ws_lo, ws_hi = np.asarray(ws.lo) + tol, np.asarray(ws.hi) - tol
            rows.rho_ub = min(rows.rho_ub, _const_box(pad, ws_lo, ws_hi))
            keep = ws_mask.any(axis=1) & ~covered & (idx_all > pinned_to)
            parked_ws = keep & still[idx_all]
            if parked_ws.any():
                rows.rho_ub = min(
                    rows.rho_ub, _const_box(still_pos[idx_all[parked_ws]], ws_lo, ws_hi)
                )
                keep &= ~still[idx_all]
            lab = rows.label_id(f"workspace of `{name}`")
            _box_rows(
                rows,
                lay,
                g,
                idx_all[keep],
                ws_lo,
                ws_hi,
                tight,
                np.full(int(keep.sum()), lab),
                ws_mask[keep],
            )
        for q, faces in sorted(terms.obstacles.get(name, {}).items()):
            obs = clauses.obstacles[name][q]
            idx = np.flatnonzero(faces >= 0)
            if idx.size and idx[0] <= pinned_to:
                out = np.concatenate([np.asarray(obs.box.lo) - pad, pad - np.asarray(obs.box.hi)])
                rows.rho_ub = min(rows.rho_ub, float(out.max()) - tol)
                idx = idx[idx > pinned_to]
            if still[idx].any():
                q_pos = still_pos[idx[still[idx]]]
                out_m = face_margins(q_pos, obs.box).max(axis=1)
                rows.rho_ub = min(rows.rho_ub, float(out_m.min()) - tol)
                idx = idx[~still[idx]]
            if idx.size == 0:
                continue
            f = faces[idx]
            axis, side = f // 2, f % 2
            cols, vals = lay.sample_rows(g, idx, axis)
            cols = np.concatenate([cols, np.full((idx.size, 1), lay.rho)], axis=1)
            sign = np.where(side == 0, 1.0, -1.0)  # lo side: p + ρ ≤ lo; hi side: p − ρ ≥ hi
            vals = np.concatenate([vals, sign[:, None]], axis=1)
            lo = np.asarray(obs.box.lo)[axis] - tol
            hi = np.asarray(obs.box.hi)[axis] + tol
            lb = np.where(side == 0, -INF, hi)
            ub = np.where(side == 0, lo, INF)
            rows.add(cols, vals, lb, ub, f"clearance of `{name}` from obstacle `{obs.region}`")
    add_requirement_rows(clauses.requirements, mission, lay, rows, nlp_stride)
    return rows


def _sparse(rows: Rows, nx: int) -> tuple[ca.DM, FloatArray, FloatArray, IntArray]:
    r, c, v, lb, ub, lab = rows.triplets()
    return ca.DM.triplet(r.tolist(), c.tolist(), v.tolist(), rows.count, nx), lb, ub, lab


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
    T, n = lay.period, lay.n
    tol = autopilot_margin(mission)  # room for the autopilot's straight legs
    rows = build_rows(mission, lay, windows, clauses, terms, nlp_stride)
    a_lin, lbl, ubl, lab = _sparse(rows, lay.nx)
    x = ca.SX.sym("x", lay.nx)
    sep_parts: list[Any] = []
    lbg, ubg = [lbl], [ubl]
    sep_labels: list[str] = []
    sep_sizes: list[int] = []
    col = {d: i for i, d in enumerate(lay.drones)}
    parked = {d: parked_samples(windows[d], n, lay.per) for d in lay.drones}
    sep_ub = INF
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
            sep_ub = min(sep_ub, float(gap) - gamma)
            idx = idx[~both]
        if idx.size == 0:
            continue
        diffs = []
        for j in range(3):
            ca_, va = lay.sample_rows(col[a], idx, np.full(idx.size, j))
            ra = np.repeat(np.arange(idx.size), 3)
            m_a = ca.DM.triplet(
                ra.tolist(), ca_.ravel().tolist(), va.ravel().tolist(), idx.size, lay.nx
            )
            if b in col:
                cb, vb = lay.sample_rows(col[b], idx, np.full(idx.size, j))
                m_b = ca.DM.triplet(
                    ra.tolist(), cb.ravel().tolist(), vb.ravel().tolist(), idx.size, lay.nx
                )
                diffs.append(ca.mtimes(m_a - m_b, x))
            else:
                diffs.append(ca.mtimes(m_a, x) - ca.DM(constant[b][idx, j]))
        dist = ca.sqrt(diffs[0] ** 2 + diffs[1] ** 2 + diffs[2] ** 2 + 1e-8)
        sep_parts.append(dist - x[lay.rho])
        lbg.append(np.full(idx.size, gamma))
        ubg.append(np.full(idx.size, INF))
        sep_labels.append(f"separation of `{a}` and `{b}`")
        sep_sizes.append(idx.size)
    # energy: Σ (30/7) δ² / T³ over the free segments, δ = D x (a sparse linear map)
    w_energy = mission.objective.energy_weight
    lbx = np.full(lay.nx, -INF)
    ubx = np.full(lay.nx, INF)
    x0 = np.zeros(lay.nx)
    d_rows: list[IntArray] = []
    d_cols: list[IntArray] = []
    d_vals: list[FloatArray] = []
    n_d = 0
    for g, d in enumerate(lay.drones):
        drone, win = mission.drone(d), windows[d]
        p0, v0 = start[d]
        lay.pack(x0, g, p0, v0)
        vmax = np.asarray(drone.v_max)
        vcols = lay.vcol(g, np.arange(n + 1)[:, None], np.arange(3)[None, :])
        lbx[vcols], ubx[vcols] = -vmax, vmax
        k_pin = max(win.pinned_until, 0)
        kp = np.arange(k_pin + 1)[:, None]
        pc, vc = lay.pcol(g, kp, np.arange(3)[None, :]), lay.vcol(g, kp, np.arange(3)[None, :])
        if win.prefix is None:
            lbx[pc] = ubx[pc] = x0[pc] = np.asarray(win.pad)[None, :]
            lbx[vc] = ubx[vc] = x0[vc] = 0.0
        else:
            lbx[pc] = ubx[pc] = x0[pc] = np.asarray(win.prefix[0])[: k_pin + 1]
            lbx[vc] = ubx[vc] = x0[vc] = np.asarray(win.prefix[1])[: k_pin + 1]
        for hold in win.windows:  # the autopilot hovers still at a target: zero velocity at
            if hold.kind == "target":  # the hold's waypoints makes the primitives stand still
                kq = np.arange(max(hold.ka, k_pin + 1), hold.kb + 1)[:, None]
                vq = lay.vcol(g, kq, np.arange(3)[None, :])
                lbx[vq] = ubx[vq] = 0.0
        for ka, kb, spot in win.parked:  # on the ground between sorties and after the last
            kq = np.arange(ka, kb + 1)[:, None]
            pq, vq = lay.pcol(g, kq, np.arange(3)[None, :]), lay.vcol(g, kq, np.arange(3)[None, :])
            lbx[pq] = ubx[pq] = x0[pq] = np.asarray(spot)[None, :]
            lbx[vq] = ubx[vq] = x0[vq] = 0.0
        ks = np.repeat(np.arange(k_pin + 1, n + 1), 3)
        js = np.tile(np.arange(3), n - k_pin)
        m = ks.size
        r = np.arange(n_d, n_d + m)
        d_rows += [r, r, r]
        d_cols += [lay.pcol(g, ks, js), lay.pcol(g, ks - 1, js), lay.vcol(g, ks - 1, js)]
        d_vals += [np.ones(m), -np.ones(m), np.full(m, -T)]
        n_d += m
    x0 = np.clip(x0, lbx, ubx)
    ubx[lay.rho] = min(RHO_CAP, rows.rho_ub, sep_ub)
    lbx[lay.rho] = min(-RHO_CAP, ubx[lay.rho])
    d_mat = ca.DM.triplet(
        np.concatenate(d_rows).tolist() if d_rows else [],
        np.concatenate(d_cols).tolist() if d_cols else [],
        np.concatenate(d_vals).tolist() if d_vals else [],
        n_d,
        lay.nx,
    )
    # MX graph: the linear rows and the energy are sparse products (their derivatives are
    # constant matrices); only the separation terms are expanded SX.
    xm = ca.MX.sym("x", lay.nx)
    g_m = [ca.mtimes(a_lin, xm)]
    if sep_parts:
        sep_fun = ca.Function("sep", [x], [ca.vertcat(*sep_parts)])
        g_m.append(sep_fun(xm))
    g_all = ca.vertcat(*g_m)
    lbg_all, ubg_all = np.concatenate(lbg), np.concatenate(ubg)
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
    reg = max(w_energy, 1e-6)
    f = -xm[lay.rho] + reg * ENERGY_GAIN / T**3 * ca.sumsqr(ca.mtimes(d_mat, xm))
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
    solver = ca.nlpsol(name, "ipopt", {"x": xm, "f": f, "g": g_all}, opts)
    sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg_all, ubg=ubg_all)
    stats = solver.stats()
    xs = np.asarray(sol["x"]).ravel()
    rho = float(xs[lay.rho])
    gs = np.asarray(sol["g"]).ravel()
    labels = list(rows.labels) + sep_labels
    label_of = np.concatenate(
        [lab] + [np.full(s, len(rows.labels) + i) for i, s in enumerate(sep_sizes)]
    ).astype(np.int64)
    slack_all = np.minimum(gs - lbg_all, ubg_all - gs)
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
        lay.drones, pos, vel, rho, report, tuple(tight_labels), time.perf_counter() - t0
    )
