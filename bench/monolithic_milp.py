"""The monolithic alternative: a mission's STL specification as ONE big-M MILP on HiGHS.

Input: a `Mission`. Output: a `MilpResult` (size, status, gap, the max-min margin ρ, the
waypoints of every drone and the visits, refills and finish it chose), which `to_plan` and
`to_trajectory` turn into the project's Plan and Trajectory IR so that the project's own
verifier can give its exact robustness.

The encoding follows Raman et al. (CDC 2014), as stlpy's `GurobiMICPSolver` does: a binary
per disjunct, big-M rows `a·p − b ≥ ρ − M(1 − z)`, conjunctions as rows that share ρ, and
the objective max ρ (the max-min margin). Time is the waypoint grid k = 0..N of period T;
the dynamics are the project's quintic primitives, linear in (p, v): v_{k+1} = v_k +
(15/8)·δ_k/T with δ_k = p_{k+1} − p_k − T·v_k, |δ_k| ≤ a_max·T²·√3/5 (the exact peak
acceleration), |v_k| ≤ v_max (the peak velocity of a segment is at a waypoint).

What it encodes, per clause of φ (`missionc.stl.lower.lower`):
- ws: the workspace margins ≥ ρ at every waypoint and `per` samples of each segment.
- obs: per obstacle, drone and segment, six face binaries (Σ ≥ 1) whose face margin ≥ ρ at
  the segment's samples (the face is kept over the whole segment, Richards and How).
- dis: per pair and segment, six binaries on ±(p_a − p_b)_i ≥ Γ + ρ at the samples: the
  largest coordinate difference is a lower bound of the Euclidean distance.
- tr: a binary s[q, d, k] per target, drone and start waypoint, Σ_{d,k} s = 1 (eventually,
  by some drone); s = 1 holds q's box with margin ρ over waypoints k..k + T_ins/T.
- rs: a payload c[d, k] ∈ [0, capacity], c[d, 0] = capacity, c[d, k+1] ≤ c[d, k] − (the
  installs ending at k) + capacity·(a refill ending at k); a refill binary r[d, s, k] holds
  station s over T_rs. So a drone installs at most `capacity` diverters between refills.
- hm: a monotone binary f[d, k] (done), f[d, N] = 1, f = 1 holds the home box.
- req: `always[a, b]` of conjunctions of affine bounds on x, y, z (others: ValueError).
- A drone holds at most one target, station or home at a time, and holds it at rest (zero
  velocity at the hold's waypoints, so the primitive between them stands still: the rows
  at the waypoints hold between them too), as the project's trajectories do.
Left out: the take-off and landing columns, the autopilot's legs, the energy term; dis is
the L∞ lower bound; obs and ws are checked at `per` samples per segment, not at every T_s.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.ir.formula import CmpOp, SignalKind
from missionc.ir.mission import Box, Mission
from missionc.ir.plan import DronePlan, Plan, SolveStatus, Sortie, Visit
from missionc.ir.stl import Always, And, Compare, Num, Sig, StlFormula
from missionc.ir.trajectory import DroneTrajectory, SolverReport, Trajectory
from missionc.stl.lower import lower_formula
from missionc.vehicle.primitives import VELOCITY_GAIN, delta_bound, shape_position

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

PER_DEFAULT = 4
"""Samples per segment at which ws, obs, dis and the requirements are encoded (the waypoint
and three inside: every 0.25 s at T = 1 s)."""
RHO_MAX = 10.0
"""m: an upper bound on ρ (the margins of any bounded spec are far smaller)."""


class _Model:
    """Columns and rows of a MILP, rows kept as sparse triplets until `highs()`."""

    def __init__(self) -> None:
        self.lb: list[float] = []
        self.ub: list[float] = []
        self.integer: list[int] = []
        self.row_lo: list[float] = []
        self.row_hi: list[float] = []
        self.entries: list[tuple[IntArray, FloatArray]] = []

    @property
    def n_cols(self) -> int:
        return len(self.lb)

    def cols(self, shape: tuple[int, ...], lb: float, ub: float, integer: bool = False) -> IntArray:
        n = int(np.prod(shape))
        start = self.n_cols
        self.lb += [lb] * n
        self.ub += [ub] * n
        if integer:
            self.integer += range(start, start + n)
        return np.arange(start, start + n, dtype=np.int64).reshape(shape)

    def row(
        self, idx: list[int] | IntArray, coef: list[float] | FloatArray, lo: float, hi: float
    ) -> None:
        self.entries.append((np.asarray(idx, dtype=np.int64), np.asarray(coef, dtype=np.float64)))
        self.row_lo.append(lo)
        self.row_hi.append(hi)


@dataclass(frozen=True, slots=True)
class MilpSize:
    binaries: int
    continuous: int
    rows: int
    nonzeros: int


@dataclass(frozen=True, slots=True)
class MilpResult:
    """What HiGHS returned. `positions`/`velocities` per drone [N+1, 3] (empty when no
    solution); `visits` (drone, target, start waypoint), `refills` (drone, station, start
    waypoint), `finish` (drone → first done waypoint); `improvements` (time s, ρ) of each
    better solution HiGHS found."""

    size: MilpSize
    status: str
    has_solution: bool
    rho: float
    bound: float
    gap: float
    build_s: float
    solve_s: float
    positions: dict[str, FloatArray]
    velocities: dict[str, FloatArray]
    visits: tuple[tuple[str, str, int], ...]
    refills: tuple[tuple[str, str, int], ...]
    finish: dict[str, int]
    improvements: tuple[tuple[float, float], ...] = ()


@dataclass
class _Vars:
    rho: int
    p: dict[str, IntArray]  # [N+1, 3]
    v: dict[str, IntArray]
    visit: dict[tuple[str, str], IntArray]  # (target, drone) → [K_q] start waypoints
    refill: dict[tuple[str, str], IntArray]  # (drone, station) → [K_r]
    done: dict[str, IntArray]  # [N+1]


def _points(n: int, per: int, period: float) -> list[tuple[int, float, float, float]]:
    """Sample points of segment k as (k, a, b, c): p = a·p_k + b·p_{k+1} + c·v_k; the
    waypoint k itself and `per` − 1 interior samples (waypoint k+1 is the next segment's)."""
    out = []
    for k in range(n):
        for j in range(per):
            s = j / per
            c = float(shape_position(np.array([s]))[0])
            out.append((k, 1.0 - c, c, s * period - c * period))
    return out


def _time(pt: tuple[int, float, float, float], period: float) -> float:
    """The time of a sample point (k, a, b, c): t_k + s·T, s read back from b = c(s)."""
    k, _, b, c = pt
    # c = s·T − b·T, so s = c/T + b
    return (k + c / period + b) * period


def _segments(k: int, waypoint: bool, n: int) -> list[int]:
    """The segments whose binaries a sample point of segment k (or waypoint k) is under."""
    if not waypoint:
        return [k]
    return [j for j in (k - 1, k) if 0 <= j < n]


def _affine_rows(
    m: _Model,
    x: _Vars,
    drone: str,
    pts: list[tuple[int, float, float, float]],
    axis: int,
    sign: float,
    bound: float,
    ind: IntArray | None,
    big_m: float,
) -> None:
    """sign·p_axis(point) − bound ≥ ρ − M·(1 − Σ ind) at each point (no ind: plain rows)."""
    p, v = x.p[drone], x.v[drone]
    for k, a, b, c in pts:
        idx = [int(p[k, axis]), x.rho]
        coef = [sign * a, -1.0]
        if b:
            idx.append(int(p[k + 1, axis]))
            coef.append(sign * b)
        if c:
            idx.append(int(v[k, axis]))
            coef.append(sign * c)
        lo = bound
        if ind is not None:
            idx += [int(i) for i in ind]
            coef += [-big_m] * len(ind)
            lo = bound - big_m
        m.row(idx, coef, lo, math.inf)


def _box_rows(
    m: _Model, x: _Vars, drone: str, k: int, box: Box, ind: IntArray, big_m: float
) -> None:
    """Waypoint k of `drone` in `box` with margin ρ when Σ ind = 1."""
    for axis in range(3):
        for sign, bound in ((1.0, box.lo[axis]), (-1.0, -box.hi[axis])):
            _affine_rows(m, x, drone, [(k, 1.0, 0.0, 0.0)], axis, sign, bound, ind, big_m)


def _requirement_rows(
    m: _Model, x: _Vars, f: StlFormula, pts: list[tuple[int, float, float, float]], period: float
) -> None:
    """always[a, b] of a conjunction of `x|y|z(d) op const` (a ValueError otherwise), at the
    sample points `pts` inside [a, b]."""
    if not isinstance(f, Always):
        raise ValueError("only always[a, b] requirements are encoded")
    lo_t, hi_t = f.interval.lo - 1e-9, f.interval.hi + 1e-9
    body = f.child.children if isinstance(f.child, And) else (f.child,)
    axes = {SignalKind.X: 0, SignalKind.Y: 1, SignalKind.Z: 2}
    for c in body:
        ok = isinstance(c, Compare) and isinstance(c.left, Sig) and isinstance(c.right, Num)
        if not ok or c.left.kind not in axes:  # type: ignore[union-attr]
            raise ValueError("only bounds `x|y|z(drone) op number` are encoded")
        assert isinstance(c, Compare) and isinstance(c.left, Sig) and isinstance(c.right, Num)
        axis, drone, value = axes[c.left.kind], c.left.drones[0], c.right.value
        sign = 1.0 if c.op in (CmpOp.GT, CmpOp.GE) else -1.0
        inside = [pt for pt in pts if lo_t <= _time(pt, period) <= hi_t]
        _affine_rows(m, x, drone, inside, axis, sign, sign * value, None, 0.0)


def encode(mission: Mission, per: int = PER_DEFAULT) -> tuple[_Model, _Vars]:
    """The MILP of the module docstring; `per` samples per segment for ws, obs and dis."""
    t = mission.timing
    period = t.period
    n = round(t.horizon / period)
    n_ins = math.ceil(t.t_install / period - 1e-9)
    n_rs = math.ceil(t.t_refill / period - 1e-9)
    ws = mission.workspace
    extent = max(h - lo for lo, h in zip(ws.lo, ws.hi, strict=True))
    big_m = 2.0 * extent + 2.0 * RHO_MAX + mission.safety.separation
    m = _Model()
    x = _Vars(m.cols((1,), 0.0, RHO_MAX)[0].item(), {}, {}, {}, {}, {})  # ρ ≥ 0, as stlpy
    drones = [d.name for d in mission.drones]
    for d in mission.drones:
        x.p[d.name] = m.cols((n + 1, 3), -math.inf, math.inf)
        x.v[d.name] = m.cols((n + 1, 3), -math.inf, math.inf)
        for axis in range(3):
            m.lb[int(x.v[d.name][0, axis])] = m.ub[int(x.v[d.name][0, axis])] = 0.0
            m.lb[int(x.p[d.name][0, axis])] = m.ub[int(x.p[d.name][0, axis])] = d.pad[axis]
            for k in range(1, n + 1):
                col = int(x.v[d.name][k, axis])
                m.lb[col], m.ub[col] = -d.v_max[axis], d.v_max[axis]
    last = n - 1  # an event must end before the last waypoint to be seen
    for q in mission.targets:
        for d in drones:
            x.visit[(q.name, d)] = m.cols((max(0, last - n_ins + 1),), 0, 1, True)
    for d in drones:
        for s in mission.stations:
            x.refill[(d, s.name)] = m.cols((max(0, last - n_rs + 1),), 0, 1, True)
        x.done[d] = m.cols((n + 1,), 0, 1, True)
    pts = [*_points(n, per, period), (n, 1.0, 0.0, 0.0)]

    for d in mission.drones:
        p, v = x.p[d.name], x.v[d.name]
        dmax = np.asarray(delta_bound(np.asarray(d.a_max), period), dtype=np.float64)
        avail = math.ceil(d.available_from / period - 1e-9)
        for k in range(n):
            for a in range(3):
                # δ = p_{k+1} − p_k − T v_k, |δ| ≤ δ_max; v_{k+1} − v_k − (15/8)/T δ = 0
                idx = [int(p[k + 1, a]), int(p[k, a]), int(v[k, a])]
                m.row(idx, [1.0, -1.0, -period], -float(dmax[a]), float(dmax[a]))
                g = VELOCITY_GAIN / period
                idx2 = [int(v[k + 1, a]), int(v[k, a]), int(p[k + 1, a]), int(p[k, a])]
                m.row(idx2, [1.0, -1.0 + g * period, -g, g], 0.0, 0.0)
                if k + 1 <= avail:
                    m.row([int(p[k + 1, a])], [1.0], d.pad[a], d.pad[a])
        # ws
        for a in range(3):
            _affine_rows(m, x, d.name, pts, a, 1.0, ws.lo[a], None, big_m)
            _affine_rows(m, x, d.name, pts, a, -1.0, -ws.hi[a], None, big_m)
        # obs: face binaries per segment, rows at its samples and both waypoints
        for o in mission.obstacles:
            solid = o.solid
            axes = np.asarray(solid.axes, dtype=np.float64)
            z = m.cols((n, 6), 0, 1, True)
            for k in range(n):
                m.row(z[k], np.ones(6), 1.0, math.inf)
            for k, a0, b0, c0 in pts:
                segs = _segments(k, b0 == 0.0 and c0 == 0.0, n)
                for seg in segs:
                    for f in range(6):
                        i, upper = divmod(f, 2)
                        sign = 1.0 if upper else -1.0
                        bnd = solid.hi[i] if upper else -solid.lo[i]
                        idx = [x.rho]
                        coef = [-1.0]
                        for a in range(3):
                            w = sign * axes[i, a]
                            if w == 0.0:
                                continue
                            idx.append(int(p[k, a]))
                            coef.append(w * a0)
                            if b0:
                                idx.append(int(p[k + 1, a]))
                                coef.append(w * b0)
                            if c0:
                                idx.append(int(v[k, a]))
                                coef.append(w * c0)
                        idx.append(int(z[seg, f]))
                        coef.append(-big_m)
                        m.row(idx, coef, bnd - big_m, math.inf)
    # dis
    gamma = mission.safety.separation
    for ia, a_name in enumerate(drones):
        for b_name in drones[ia + 1 :]:
            z = m.cols((n, 6), 0, 1, True)
            for k in range(n):
                m.row(z[k], np.ones(6), 1.0, math.inf)
            pa, va, pb, vb = x.p[a_name], x.v[a_name], x.p[b_name], x.v[b_name]
            for k, a0, b0, c0 in pts:
                segs = _segments(k, b0 == 0.0 and c0 == 0.0, n)
                for seg in segs:
                    for f in range(6):
                        axis, neg = divmod(f, 2)
                        sign = -1.0 if neg else 1.0
                        idx = [x.rho, int(pa[k, axis]), int(pb[k, axis])]
                        coef = [-1.0, sign * a0, -sign * a0]
                        if b0:
                            idx += [int(pa[k + 1, axis]), int(pb[k + 1, axis])]
                            coef += [sign * b0, -sign * b0]
                        if c0:
                            idx += [int(va[k, axis]), int(vb[k, axis])]
                            coef += [sign * c0, -sign * c0]
                        idx.append(int(z[seg, f]))
                        coef.append(-big_m)
                        m.row(idx, coef, gamma - big_m, math.inf)
    # tr: exactly one visit per target; holds
    for q in mission.targets:
        all_starts = np.concatenate([x.visit[(q.name, d)] for d in drones])
        m.row(all_starts, np.ones(all_starts.size), 1.0, 1.0)
    for d in mission.drones:
        cap = float(d.capacity)
        hold: list[list[int]] = [[] for _ in range(n + 1)]
        installs: list[list[int]] = [[] for _ in range(n + 1)]  # visits ending at k
        refills: list[list[int]] = [[] for _ in range(n + 1)]  # refills ending at k
        for q in mission.targets:
            s = x.visit[(q.name, d.name)]
            for j in range(n + 1):
                ks = [int(s[k]) for k in range(max(0, j - n_ins), min(s.size, j + 1))]
                if ks:
                    _box_rows(m, x, d.name, j, q.box, np.asarray(ks), big_m)
                    hold[j] += ks
            for k in range(s.size):
                installs[k + n_ins].append(int(s[k]))
        for st in mission.stations:
            r = x.refill[(d.name, st.name)]
            for j in range(n + 1):
                ks = [int(r[k]) for k in range(max(0, j - n_rs), min(r.size, j + 1))]
                if ks:
                    _box_rows(m, x, d.name, j, st.box, np.asarray(ks), big_m)
                    hold[j] += ks
            for k in range(r.size):
                refills[k + n_rs].append(int(r[k]))
        f = x.done[d.name]
        home = mission.home_box(d)
        m.lb[int(f[n])] = 1.0
        for j in range(n + 1):
            if j < n:
                m.row([int(f[j + 1]), int(f[j])], [1.0, -1.0], 0.0, math.inf)
            _box_rows(m, x, d.name, j, home, np.asarray([int(f[j])]), big_m)
            hold[j].append(int(f[j]))
        for j in range(n + 1):
            m.row(hold[j], np.ones(len(hold[j])), -math.inf, 1.0)
            for a in range(3):
                vm = d.v_max[a]
                vc = int(x.v[d.name][j, a])
                for sgn in (1.0, -1.0):
                    m.row([vc, *hold[j]], [sgn, *([vm] * len(hold[j]))], -math.inf, vm)
        c = m.cols((n + 1,), 0.0, cap)
        m.lb[int(c[0])] = cap
        for k in range(n):
            idx = [int(c[k + 1]), int(c[k]), *installs[k], *refills[k]]
            coef = [1.0, -1.0, *([1.0] * len(installs[k])), *([-cap] * len(refills[k]))]
            m.row(idx, coef, -math.inf, 0.0)
    for r in mission.requirements:
        _requirement_rows(m, x, lower_formula(mission, r.formula), pts, period)
    return m, x


def _status(h: object) -> str:
    import highspy

    assert isinstance(h, highspy.Highs)
    return h.modelStatusToString(h.getModelStatus())


def solve(
    mission: Mission, per: int = PER_DEFAULT, time_limit: float = 600.0, seed: int = 0
) -> MilpResult:
    """Encode and solve with HiGHS (one thread, `seed`, `time_limit` s)."""
    import highspy

    start = time.perf_counter()
    m, x = encode(mission, per)
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    h.setOptionValue("random_seed", seed)
    h.setOptionValue("time_limit", float(time_limit))
    n = m.n_cols
    cost = np.zeros(n)
    cost[x.rho] = 1.0
    h.addVars(n, np.asarray(m.lb), np.asarray(m.ub))
    h.changeColsCost(n, np.arange(n, dtype=np.int32), cost)
    ints = np.asarray(m.integer, dtype=np.int32)
    h.changeColsIntegrality(ints.size, ints, np.full(ints.size, highspy.HighsVarType.kInteger))
    starts = np.cumsum([0] + [e[0].size for e in m.entries[:-1]]).astype(np.int32)
    idx = np.concatenate([e[0] for e in m.entries]).astype(np.int32)
    val = np.concatenate([e[1] for e in m.entries])
    h.addRows(len(m.row_lo), np.asarray(m.row_lo), np.asarray(m.row_hi), idx.size, starts, idx, val)
    h.changeObjectiveSense(highspy.ObjSense.kMaximize)
    found: list[tuple[float, float]] = []  # (HiGHS running time s, ρ) of each better solution

    def improved(e: highspy.highs.HighsCallbackEvent) -> None:
        found.append((float(e.data_out.running_time), float(e.data_out.objective_function_value)))

    h.cbMipImprovingSolution.subscribe(improved)
    built = time.perf_counter()
    h.run()
    solved = time.perf_counter()
    info = h.getInfo()
    has = info.primal_solution_status == 2
    size = MilpSize(len(m.integer), n - len(m.integer), len(m.row_lo), int(idx.size))
    col = np.asarray(h.getSolution().col_value) if has else np.zeros(n)
    pos = {d: col[x.p[d]] for d in x.p} if has else {}
    vel = {d: col[x.v[d]] for d in x.v} if has else {}
    visits = tuple(
        (d, q, int(k)) for (q, d), s in x.visit.items() for k in np.flatnonzero(col[s] > 0.5) if has
    )
    refills = tuple(
        (d, st, int(k))
        for (d, st), r in x.refill.items()
        for k in np.flatnonzero(col[r] > 0.5)
        if has
    )
    finish = {d: int(np.argmax(col[f] > 0.5)) for d, f in x.done.items()} if has else {}
    return MilpResult(
        size=size,
        status=_status(h),
        has_solution=has,
        rho=float(info.objective_function_value) if has else math.nan,
        bound=float(info.mip_dual_bound),
        gap=float(info.mip_gap),
        build_s=built - start,
        solve_s=solved - built,
        positions=pos,
        velocities=vel,
        visits=tuple(sorted(visits, key=lambda e: (e[0], e[2]))),
        refills=tuple(sorted(refills, key=lambda e: (e[0], e[2]))),
        finish=finish,
        improvements=tuple(found),
    )


def to_trajectory(mission: Mission, result: MilpResult) -> Trajectory:
    """The MILP's waypoints as Trajectory IR (the same primitives the verifier samples)."""
    drones = tuple(
        DroneTrajectory(
            d.name,
            tuple((float(a), float(b), float(c)) for a, b, c in result.positions[d.name]),
            tuple((float(a), float(b), float(c)) for a, b, c in result.velocities[d.name]),
        )
        for d in mission.drones
    )
    report = SolverReport("monolithic", result.status, result.has_solution, 0, result.rho)
    return Trajectory(mission.name, mission.timing.period, drones, "monolithic_milp", (report,))


def to_plan(mission: Mission, result: MilpResult) -> Plan:
    """The visits, refills and finish the MILP chose, as Plan IR: a drone's sorties end at its
    refills (those after at least one install; others change no payload) and at its finish."""
    t = mission.timing
    period = t.period
    n_ins = math.ceil(t.t_install / period - 1e-9)
    n_rs = math.ceil(t.t_refill / period - 1e-9)
    plans = []
    for d in mission.drones:
        events = sorted(
            [(k, 0, q) for dd, q, k in result.visits if dd == d.name]
            + [(k, 1, s) for dd, s, k in result.refills if dd == d.name]
        )
        fin = result.finish[d.name]
        sorties: list[Sortie] = []
        takeoff, station, visits = 0.0, d.start, []
        for k, kind, name in events:
            if kind == 0:
                visits.append(Visit(name, k * period, (k + n_ins) * period))
            elif visits:
                land, end = k * period, (k + n_rs) * period
                sorties.append(
                    Sortie(
                        d.name, len(sorties), station, name, takeoff, land, end, tuple(visits), 0.0
                    )
                )
                takeoff, station, visits = end, name, []
        if visits or fin > 0:
            land = fin * period
            sorties.append(
                Sortie(
                    d.name, len(sorties), station, d.home, takeoff, land, land, tuple(visits), 0.0
                )
            )
        plans.append(DronePlan(d.name, d.start, d.home, tuple(sorties)))
    finish = max((p.finish for p in plans), default=0.0)
    status = SolveStatus.OPTIMAL if result.status == "Optimal" else SolveStatus.TIME_LIMIT
    return Plan(
        mission.name,
        mission.objective.kind,
        result.rho,
        result.bound,
        result.gap,
        status,
        tuple(plans),
        0.0,
        finish,
    )
