"""The assignment optimum equals an exhaustive search on tiny instances (both objectives)."""

from __future__ import annotations

import itertools
from functools import cache

import numpy as np
import pytest
from assign_builders import drone, mission, station
from assign_check import check_plan

from missionc.assign import assign
from missionc.assign.trips import Geometry, geometry
from missionc.ir.mission import Mission, ObjectiveKind
from missionc.ir.plan import SolveStatus

Option = tuple[int, float]  # (periods, metres)


def _pareto(opts: list[Option], horizon: int) -> tuple[Option, ...]:
    out: list[Option] = []
    for t, d in sorted(set(opts)):
        if t <= horizon and (not out or d < out[-1][1] - 1e-9):
            out.append((t, d))
    return tuple(out)


def drone_options(geo: Geometry, d: int, cap: int) -> dict[frozenset[int], tuple[Option, ...]]:
    """Every (time, distance)-Pareto schedule of drone d covering each subset of targets:
    sorties of ≤ cap targets in any order between any stations, refill between sorties,
    ending at home (a last ferry when needed)."""
    n, n_st = len(geo.target_names), geo.n_stations
    home, start, refill = int(geo.home[d]), int(geo.start[d]), geo.refill

    def sortie(s: int, seq: tuple[int, ...], e: int) -> Option:
        t = int(geo.t_st[d][s, seq[0]]) + int(geo.t_tn[d][seq[-1], e]) + len(seq) * geo.install
        dist = float(geo.st[s, seq[0]] + geo.tn[seq[-1], e])
        for a, b in itertools.pairwise(seq):
            t += int(geo.t_tt[d][a, b])
            dist += float(geo.tt[a, b])
        return t, dist

    @cache
    def rest(left: frozenset[int], s: int) -> tuple[Option, ...]:
        if not left:
            if s == home:
                return ((-refill, 0.0),)
            return ((int(geo.t_sn[d][s, home]), float(geo.sn[s, home])),)
        opts: list[Option] = []
        for k in range(1, min(cap, len(left)) + 1):
            for seq in itertools.permutations(sorted(left), k):
                for e in range(n_st):
                    t, dist = sortie(s, seq, e)
                    for t2, d2 in rest(left - frozenset(seq), e):
                        opts.append((t + refill + t2, dist + d2))
        return _pareto(opts, geo.horizon + refill)

    out: dict[frozenset[int], tuple[Option, ...]] = {}
    for k in range(n + 1):
        for sub in itertools.combinations(range(n), k):
            key = frozenset(sub)
            if not sub:
                ferry = (
                    (0, 0.0)
                    if start == home
                    else (int(geo.t_sn[d][start, home]), float(geo.sn[start, home]))
                )
                out[key] = _pareto([ferry], geo.horizon)
            else:
                out[key] = _pareto(list(rest(key, start)), geo.horizon)
    return out


def exhaustive(m: Mission) -> tuple[float, float]:
    """(best makespan periods, its least distance) and the least distance overall,
    returned as (distance optimum, makespan optimum periods, distance at that makespan)."""
    geo = geometry(m)
    n = len(m.targets)
    per = [drone_options(geo, d, dr.capacity) for d, dr in enumerate(m.drones)]
    return best_split(per, n)  # type: ignore[return-value]


def best_split(
    per: list[dict[frozenset[int], tuple[Option, ...]]], n: int
) -> tuple[float, tuple[float, float]]:
    """Over every split of the n targets between two drones (their options `per`): the least
    distance, and (least makespan, least distance at it)."""
    everything = frozenset(range(n))
    best_dist, best_mk = np.inf, (np.inf, np.inf)
    for k in range(n + 1):
        for sub in itertools.combinations(range(n), k):
            a = frozenset(sub)
            for (t1, d1), (t2, d2) in itertools.product(per[0][a], per[1][everything - a]):
                best_dist = min(best_dist, d1 + d2)
                best_mk = min(best_mk, (max(t1, t2), d1 + d2))
    return best_dist, best_mk


def _instance(seed: int, kind: ObjectiveKind, horizon: float) -> Mission:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 8))
    xs = np.sort(rng.uniform(0, 30, n))
    targets = [(float(x), float(rng.uniform(-1, 1)), float(rng.uniform(8, 11))) for x in xs]
    rs1, rs2 = station("rs1", 6, -7), station("rs2", 24, -7)
    caps = [(2, 3), (3, 2), (2, 2)][seed % 3]
    drones = [drone("d1", rs1, caps[0]), drone("d2", rs2 if seed % 2 else rs1, caps[1])]
    return mission(targets, [rs1, rs2], drones, kind=kind, horizon=horizon)


CASES = [(seed, h) for seed in range(4) for h in (10_000.0, 140.0)]


@pytest.mark.parametrize(("seed", "horizon"), CASES)
def test_optimum_equals_exhaustive(seed: int, horizon: float) -> None:
    m_dist = _instance(seed, ObjectiveKind.DISTANCE, horizon)
    m_mk = _instance(seed, ObjectiveKind.MAKESPAN, horizon)
    best_dist, (best_mk, dist_at_mk) = exhaustive(m_dist)
    if not np.isfinite(best_dist):
        pytest.skip("instance has no plan within the horizon")
    plan = assign(m_dist)
    check_plan(m_dist, plan)
    assert plan.status is SolveStatus.OPTIMAL
    assert plan.objective == pytest.approx(best_dist, abs=1e-6)
    assert plan.total_distance == pytest.approx(best_dist, abs=1e-6)
    plan = assign(m_mk)
    check_plan(m_mk, plan)
    assert plan.status is SolveStatus.OPTIMAL
    assert plan.makespan == pytest.approx(best_mk * m_mk.timing.period)
    assert plan.objective == pytest.approx(plan.makespan)
    assert plan.total_distance == pytest.approx(dist_at_mk, abs=1e-6)
