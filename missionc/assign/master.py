"""The assignment master problem: column generation on the LP, then a Pyomo MIP on HiGHS.

Input: a `Layout` (pool of trips with ferries, geometry, objective). Output: a
`MasterResult`: the (trip, drone) pairs chosen, the objective, a proven lower bound over the
whole pool, and the status.

1. LP column generation (highspy, warm-started): start from cover slacks and the cheapest
   trip per target, price every (trip, drone) pair in numpy, add the most negative ones,
   until none is negative; the LP value is then a lower bound over the pool.
2. MIP (Pyomo, HiGHS, threads = 1, seed 0) over the generated columns, with lazily added
   connectivity cuts (a drone's sorties must chain from its start station): an upper bound.
3. Reduced-cost fixing: every pair with reduced cost ≤ UB − LB may be in a better plan; when
   those are few enough, a last MIP over them proves optimality over the pool.
"""

from __future__ import annotations

import contextlib
import io
import os
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

import highspy
import numpy as np
import pyomo.environ as pyo
from numpy.typing import NDArray
from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition
from pyomo.contrib.solver.solvers.highs import Highs

from missionc.assign.columns import ART_COST, Layout

IntArray = NDArray[np.int64]
FloatArray = NDArray[np.float64]

MAX_NEW_PER_DRONE = 400
MAX_CG_ROUNDS = 400
MAX_FIXED_COLUMNS = 6_000
MAX_CUT_ROUNDS = 60
MAX_CUTS_PER_ROUND = 20
SEED = 0
MIP_NODES = 1_000
"""Branch-and-bound nodes of one MIP solve: the deterministic work limit (the wall-clock
limit is only a safety net)."""
QUICK_NODES = 500
"""Nodes of the quick MIP over the columns the LP uses."""


@dataclass(frozen=True, slots=True)
class MasterResult:
    """`chosen[d]` lists trip indices of drone d (sorted). `status` is one of "optimal",
    "gap_limit", "time_limit", "infeasible", "error". `certified` says whether `bound`
    holds over the whole pool (CG converged)."""

    chosen: tuple[tuple[int, ...], ...]
    objective: float
    bound: float
    status: str
    certified: bool
    lp_bound: float
    n_columns: int
    cg_rounds: int
    duals: FloatArray = field(default_factory=lambda: np.zeros(0))
    """Row duals of the last LP (for bounds over every trip, `missionc.assign.bounds`)."""
    limited: bool = False
    """The wall-clock safety net stopped some solve: the result may differ between runs."""


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence the HiGHS banner written to the C-level stdout."""
    try:
        fd = os.dup(1)
    except OSError:
        yield
        return
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                yield
        finally:
            os.dup2(fd, 1)
            os.close(fd)


def _highs_lp(layout: Layout) -> highspy.Highs:
    with _quiet():
        h = highspy.Highs()  # type: ignore[no-untyped-call]
        h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    h.setOptionValue("random_seed", SEED)
    lo, hi = layout.row_bounds()
    inf = highspy.kHighsInf
    h.addRows(
        layout.n_rows,
        np.where(np.isinf(lo), -inf, lo),
        np.where(np.isinf(hi), inf, hi),
        0,
        np.zeros(0, dtype=np.int32),
        np.zeros(0, dtype=np.int32),
        np.zeros(0),
    )
    return h


def _add_cols(
    h: highspy.Highs, cols: list[tuple[list[int], list[float], float, float, float]]
) -> None:
    if not cols:
        return
    starts: list[int] = []
    idx: list[int] = []
    val: list[float] = []
    for rows, vals, *_ in cols:
        starts.append(len(idx))
        idx += rows
        val += vals
    inf = highspy.kHighsInf
    h.addCols(
        len(cols),
        np.array([c[2] for c in cols]),
        np.array([c[3] for c in cols]),
        np.array([min(c[4], inf) for c in cols]),
        len(idx),
        np.array(starts, dtype=np.int32),
        np.array(idx, dtype=np.int32),
        np.array(val, dtype=np.float64),
    )


def column_generation(
    layout: Layout, until: float | None = None
) -> tuple[list[tuple[int, int]], float, FloatArray, bool, int]:
    """Solve the LP over the pool. Returns the generated (trip, drone) pairs, the LP value,
    the final row duals, whether pricing converged, and the number of rounds."""
    h = _highs_lp(layout)
    fixed = layout.fixed_columns()
    _add_cols(h, [(r, v, c, lo, hi) for _, r, v, c, lo, hi, _ in fixed])
    _add_cols(h, [([j], [1.0], ART_COST, 0.0, np.inf) for j in range(layout.n_targets)])
    pairs: list[tuple[int, int]] = []
    have: set[tuple[int, int]] = set()
    cost = layout.cost(np.arange(len(layout.pool)))
    # seed: every ferry for every drone, and per target its cheapest trip for each drone
    seed: list[tuple[int, int]] = []
    p = layout.pool
    for d in range(layout.n_drones):
        ok = np.nonzero(layout.usable[d])[0]
        seed += [(int(r), d) for r in ok[p.size[ok] == 0]]
        trips = ok[p.size[ok] > 0]
        if trips.size:
            per = cost[trips] / p.size[trips]
            for j in range(layout.n_targets):
                has = trips[(p.targets[trips] == j).any(axis=1)]
                if has.size:
                    seed.append((int(has[np.argmin(per[np.searchsorted(trips, has)])]), d))
    seed += [pr for pr in layout.seed if layout.usable[pr[1], pr[0]]]
    rounds, converged, y, cut_rounds = 0, False, np.zeros(layout.n_rows), 0
    hcol: list[int] = []
    new = sorted(set(seed))
    value = np.inf
    while rounds < MAX_CG_ROUNDS and (until is None or time.monotonic() < until):
        new = [pr for pr in dict.fromkeys(new) if pr not in have]
        base = int(h.getNumCol())
        for k, pr in enumerate(new):
            have.add(pr)
            pairs.append(pr)
            hcol.append(base + k)
        _add_cols(h, [(*layout.trip_entries(r, d), float(cost[r]), 0.0, 1.0) for r, d in new])
        h.run()
        if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
            break
        rounds += 1
        value = float(h.getInfo().objective_function_value)
        y = np.array(h.getSolution().row_dual, dtype=np.float64)
        new = []
        for d in range(layout.n_drones):
            rc = layout.reduced_costs(d, y)
            neg = np.nonzero(rc < -1e-7)[0]
            if neg.size:
                best = neg[np.lexsort((neg, rc[neg]))][:MAX_NEW_PER_DRONE]
                new += [(int(r), d) for r in best if (int(r), d) not in have]
        if not new:
            if cut_rounds < MAX_CUT_ROUNDS and _separate(h, layout, pairs, hcol):
                cut_rounds += 1
                continue
            converged = True
            break
    if rounds:
        xs = np.array(h.getSolution().col_value, dtype=np.float64)
        idx = np.array(hcol, dtype=np.int64)
        layout.cache["support"] = np.array(
            [k for k, v in enumerate(xs[idx]) if v > 1e-6], dtype=np.int64
        )
    return pairs, value, y, converged, rounds


def _separate(
    h: highspy.Highs, layout: Layout, pairs: list[tuple[int, int]], hcol: list[int]
) -> bool:
    """Add the most violated rounded capacity cuts over windows of consecutive ranks to the
    LP (and to `layout.cuts`); True when some were added."""
    if not pairs or layout.n_targets == 0:
        return False
    x = np.array(h.getSolution().col_value, dtype=np.float64)[np.array(hcol, dtype=np.int64)]
    live = np.nonzero(x > 1e-9)[0]
    trips = np.array([pairs[k][0] for k in live], dtype=np.int64)
    sizes = layout.pool.size[np.any(layout.usable, axis=0)]
    cap = int(sizes.max()) if sizes.size else 0
    if cap == 0 or trips.size == 0:
        return False
    n = layout.n_targets
    tg = layout.pool.targets[trips]
    rk = np.where(tg >= 0, layout.geo.rank[np.maximum(tg, 0)], -1)
    ind = np.zeros((trips.size, n + 1))
    for c in range(rk.shape[1]):
        ok = rk[:, c] >= 0
        ind[np.nonzero(ok)[0], rk[ok, c] + 1] = 1.0
    cum = np.cumsum(ind, axis=1)
    have = {(a, b) for a, b, _ in layout.cuts}
    found: list[tuple[float, int, int, float]] = []
    for length in range(cap + 1, min(n, 20 * cap) + 1):
        rhs = float(-(-length // cap))
        a = np.arange(0, n - length + 1)
        touch = (cum[:, a + length] - cum[:, a]) > 0.5
        lhs = (x[live][:, None] * touch).sum(axis=0)
        for k in np.nonzero(lhs < rhs - 1e-6)[0]:
            if (int(a[k]), int(a[k]) + length - 1) not in have:
                found.append((float(lhs[k] - rhs), int(a[k]), int(a[k]) + length - 1, rhs))
    if not found:
        return False
    found.sort()
    added = found[:MAX_CUTS_PER_ROUND]
    inf = highspy.kHighsInf
    for _, a_, b_, rhs in added:
        touch = layout.touches(a_, b_)
        cols = [hcol[k] for k, (r, _) in enumerate(pairs) if touch[r]]
        h.addRow(rhs, inf, len(cols), np.array(cols, dtype=np.int32), np.ones(len(cols)))
        layout.cuts.append((a_, b_, rhs))
        row = int(h.getNumRow()) - 1
        _add_cols(h, [([row], [1.0], ART_COST, 0.0, np.inf)])
    return True


@dataclass
class _Mip:
    model: pyo.ConcreteModel
    pairs: list[tuple[int, int]]
    n_cuts: int = 0
    uncovered: bool = False
    """A row that no given column enters cannot hold (e.g. a target no pair covers): the MIP
    over these pairs is infeasible."""


def build_mip(layout: Layout, pairs: list[tuple[int, int]]) -> _Mip:
    """The Pyomo MIP over the given (trip, drone) pairs and the fixed columns."""
    m = pyo.ConcreteModel(name="assign")
    cost = layout.cost(np.arange(len(layout.pool)))
    m.X = pyo.RangeSet(0, len(pairs) - 1) if pairs else pyo.Set(initialize=[])
    m.x = pyo.Var(m.X, domain=pyo.Binary)
    fixed = layout.fixed_columns()
    m.F = pyo.RangeSet(0, len(fixed) - 1)

    def _dom(_m: pyo.ConcreteModel, k: int) -> object:
        return pyo.NonNegativeIntegers if fixed[k][6] else pyo.NonNegativeReals

    def _bounds(_m: pyo.ConcreteModel, k: int) -> tuple[float, float | None]:
        hi = fixed[k][5]
        return (fixed[k][4], None if np.isinf(hi) else hi)

    m.f = pyo.Var(m.F, domain=_dom, bounds=_bounds)
    rows: list[list[tuple[float, object]]] = [[] for _ in range(layout.n_rows)]
    for k, (r, d) in enumerate(pairs):
        for row, v in zip(*layout.trip_entries(r, d), strict=True):
            rows[row].append((v, m.x[k]))
    for k, (_, rr, vv, *_rest) in enumerate(fixed):
        for row, v in zip(rr, vv, strict=True):
            rows[row].append((v, m.f[k]))
    lo, hi = layout.row_bounds()
    m.rows = pyo.ConstraintList()
    uncovered = False
    for i, terms in enumerate(rows):
        expr = sum(v * var for v, var in terms)  # type: ignore[operator, misc]
        if not terms:
            uncovered |= not (lo[i] <= 0.0 <= hi[i])
            continue
        if lo[i] == hi[i]:
            m.rows.add(expr == float(lo[i]))
        elif np.isinf(lo[i]):
            m.rows.add(expr <= float(hi[i]))
        else:
            m.rows.add(pyo.inequality(float(lo[i]), expr, float(hi[i])))
    obj = sum(float(cost[r]) * m.x[k] for k, (r, _) in enumerate(pairs))
    obj += sum(float(c[3]) * m.f[k] for k, c in enumerate(fixed) if c[3])
    m.obj = pyo.Objective(expr=obj, sense=pyo.minimize)
    m.cuts = pyo.ConstraintList()
    _warm_start(layout, m, pairs, fixed)
    return _Mip(m, pairs, uncovered=uncovered)


def _warm_start(
    layout: Layout,
    m: pyo.ConcreteModel,
    pairs: list[tuple[int, int]],
    fixed: list[tuple[str, list[int], list[float], float, float, float, bool]],
) -> None:
    """Start values of the integer variables from `layout.seed` (the heuristic's plan),
    when every one of its pairs is a column: x, the drones' w and the makespan M."""
    seed = set(layout.seed)
    if not layout.warm_start or not seed or not seed <= set(pairs):
        return
    for k, pr in enumerate(pairs):
        m.x[k].set_value(1 if pr in seed else 0)
    flying = {d for _, d in seed}
    span = 0
    for d in flying:
        r_d = layout.ready_of(d)
        work = sum(float(layout.pool.time[d, r] + layout.geo.refill) for r, dd in seed if dd == d)
        span = max(span, int(np.ceil(r_d + work - layout.geo.refill - 1e-9)))
    for k, col in enumerate(fixed):
        name = col[0]
        if name.startswith("w["):
            m.f[k].set_value(1 if int(name[2:-1]) in flying else 0)
        elif name == "M" and layout.makespan:
            m.f[k].set_value(min(span, int(layout.geo.horizon)))


def _components(layout: Layout, chosen: list[tuple[int, int]], d: int) -> list[set[int]]:
    """Node sets of the sortie graph of drone d not connected to its start station."""
    p = layout.pool
    adj: dict[int, set[int]] = {}
    for r, dd in chosen:
        if dd != d:
            continue
        s, e = int(p.start[r]), int(p.end[r])
        adj.setdefault(s, set()).add(e)
        adj.setdefault(e, set()).add(s)
    start = int(layout.geo.start[d])
    seen: set[int] = set()
    out: list[set[int]] = []
    for root in [start, *sorted(adj)]:
        if root in seen or (root != start and root not in adj):
            continue
        comp, stack = {root}, [root]
        while stack:
            for nb in sorted(adj.get(stack.pop(), ())):
                if nb not in comp:
                    comp.add(nb)
                    stack.append(nb)
        seen |= comp
        if root != start:
            out.append(comp)
    return out


def solve_mip(
    layout: Layout, mip: _Mip, deadline: float, gap: float, nodes: int = MIP_NODES
) -> tuple[str, list[tuple[int, int]], float, float]:
    """Solve with connectivity cuts added until every drone's sorties chain. Returns status,
    chosen pairs, objective and HiGHS's bound."""
    if mip.uncovered:
        return "infeasible", [], float("inf"), float("inf")
    opt = Highs()
    p = layout.pool
    while True:
        time_limit = max(0.5, deadline - time.monotonic())
        with _quiet():
            res = opt.solve(
                mip.model,
                tee=False,
                threads=1,
                time_limit=time_limit,
                rel_gap=gap,
                solver_options={"random_seed": SEED, "mip_abs_gap": 1e-6, "mip_max_nodes": nodes},
                raise_exception_on_nonoptimal_result=False,
                load_solutions=False,
                warmstart_discrete_vars=bool(layout.seed) and layout.warm_start,
            )
        tc = res.termination_condition
        if tc in (
            TerminationCondition.provenInfeasible,
            TerminationCondition.infeasibleOrUnbounded,
        ):
            return "infeasible", [], float("inf"), float("inf")
        if res.solution_status not in (SolutionStatus.optimal, SolutionStatus.feasible):
            status = {
                TerminationCondition.maxTimeLimit: "time_limit",
                TerminationCondition.iterationLimit: "no_solution",
            }.get(tc, "error")
            return status, [], float("inf"), float("nan")
        res.solution_loader.load_vars()
        chosen = [pr for k, pr in enumerate(mip.pairs) if pyo.value(mip.model.x[k]) > 0.5]
        added = 0
        for d in range(layout.n_drones if layout.connect else 0):
            for comp in _components(layout, chosen, d):
                inside = [
                    k
                    for k, (r, dd) in enumerate(mip.pairs)
                    if dd == d and int(p.start[r]) in comp and int(p.end[r]) in comp
                ]
                cross = [
                    k
                    for k, (r, dd) in enumerate(mip.pairs)
                    if dd == d and (int(p.start[r]) in comp) != (int(p.end[r]) in comp)
                ]
                used = [k for k in inside if pyo.value(mip.model.x[k]) > 0.5]
                lhs = sum(mip.model.x[k] for k in cross)  # type: ignore[misc]
                for k in used:
                    mip.model.cuts.add(lhs >= mip.model.x[k])
                    added += 1
        mip.n_cuts += added
        if not added:
            obj = float(res.incumbent_objective)
            bound = float(res.objective_bound)
            if tc is TerminationCondition.convergenceCriteriaSatisfied:
                status = "optimal" if obj - bound <= 1e-6 + 1e-9 * abs(obj) else "gap_limit"
            elif tc is TerminationCondition.maxTimeLimit:
                status = "time_limit"
            else:
                status = "gap_limit"
            return status, sorted(chosen, key=lambda t: (t[1], t[0])), obj, bound


def solve_master(layout: Layout, time_limit: float, gap: float) -> MasterResult:
    """Column generation, MIP, and reduced-cost fixing (see the module docstring).

    Status "infeasible" is returned only when proven over the pool (the converged LP, or
    the MIP over every usable pair, has no solution); "no_solution" when the solver found
    no plan within its limits without proving that none exists."""
    deadline = time.monotonic() + time_limit
    pairs, lp_value, y, converged, rounds = column_generation(layout, deadline)

    def result(
        chosen: list[tuple[int, int]], obj: float, bound: float, status: str, n_cols: int
    ) -> MasterResult:
        per = tuple(tuple(sorted(r for r, dd in chosen if dd == d)) for d in range(layout.n_drones))
        limited = time.monotonic() >= deadline or status == "time_limit"
        return MasterResult(
            per, obj, bound, status, converged, lp_value, n_cols, rounds, y, limited
        )

    if converged and (not np.isfinite(lp_value) or lp_value >= ART_COST * 0.5):
        return result([], np.inf, np.inf, "infeasible", len(pairs))
    # a quick plan from the columns the LP uses, then the MIP over every generated column
    support = layout.cache.get("support")
    first: tuple[str, list[tuple[int, int]], float, float] = ("no_solution", [], np.inf, 0.0)
    if support is not None and 0 < len(support) < len(pairs):
        quick = build_mip(layout, [pairs[k] for k in support])
        first = solve_mip(layout, quick, deadline, gap, QUICK_NODES)
    mip = build_mip(layout, pairs)
    status, chosen, obj, _bound = solve_mip(layout, mip, deadline, gap)
    if first[1] and (not chosen or first[2] < obj - 1e-9):
        status, chosen, obj = "gap_limit" if status == "optimal" else status, first[1], first[2]
        if status in ("infeasible", "no_solution", "error"):
            status = "time_limit"
    n_cols = len(pairs)
    if not converged:
        # no valid bound over the pool (pricing did not finish): the trivial bound 0
        if status == "infeasible":
            status = "no_solution"
        elif status == "optimal":
            status = "gap_limit"
        return result(chosen, obj, 0.0, status, n_cols)
    tol = max(1e-6, gap * max(abs(obj), 1.0)) if chosen else 0.0
    if chosen and obj - lp_value <= tol:
        return result(chosen, obj, min(lp_value, obj), status, n_cols)
    # reduced-cost fixing: only pairs with rc <= UB − LB can be in a better plan
    slack = obj - lp_value if chosen else np.inf
    cand: list[tuple[float, int, int]] = []
    for d in range(layout.n_drones):
        rc = layout.reduced_costs(d, y)
        lim = slack + 1e-6 if np.isfinite(slack) else np.inf
        ok = np.nonzero(np.isfinite(rc) & (rc <= lim))[0]
        cand += [(float(rc[r]), d, int(r)) for r in ok]
    complete = len(cand) <= MAX_FIXED_COLUMNS
    if time.monotonic() >= deadline:
        if not chosen:
            return result([], np.inf, lp_value, "no_solution", n_cols)
        st = "gap_limit" if status == "optimal" else status
        return result(chosen, obj, min(lp_value, obj), st, n_cols)
    # too many: the pairs of least reduced cost (a better plan, but no proof)
    cand.sort()
    keep = set(pairs) | {(r, d) for _, d, r in cand[:MAX_FIXED_COLUMNS]}
    mip2 = build_mip(layout, sorted(keep, key=lambda t: (t[1], t[0])))
    st2, ch2, obj2, b2 = solve_mip(layout, mip2, deadline, gap)
    n_cols = len(mip2.pairs)
    if not complete:
        if ch2 and (not chosen or obj2 < obj - 1e-9):
            chosen, obj = ch2, obj2
        if not chosen:
            return result([], np.inf, lp_value, "no_solution", n_cols)
        st = "time_limit" if "time_limit" in (st2, status) else "gap_limit"
        return result(chosen, obj, min(lp_value, obj), st, n_cols)
    if st2 == "infeasible":
        return result([], np.inf, np.inf, "infeasible", n_cols)
    if ch2 and (not chosen or obj2 <= obj + 1e-9):
        status, chosen, obj = st2, ch2, obj2
    elif st2 in ("optimal", "gap_limit") and ch2:
        status = st2
    if not chosen:
        return result([], np.inf, lp_value, "no_solution", n_cols)
    bound_out = min(max(lp_value, b2) if np.isfinite(b2) else lp_value, obj)
    if status == "optimal" and (obj - bound_out) > max(gap * abs(obj), 1e-6):
        status = "gap_limit"
    return result(chosen, obj, bound_out, status, n_cols)
