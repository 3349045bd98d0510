"""Worker processes: a build with several jobs gives the bytes of a serial one, and the
verifier's parts give what the whole evaluation gives, findings included."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from scale_cases import TWO_STATIONS, artefacts, tiny_line

from missionc import api
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.pipeline import BuildContext, BuildOptions, run
from missionc.stl.robustness import evaluate
from missionc.verify import check_safety, trajectory_signals, verify
from missionc.verify.verifier import evaluate_parts, formula_drones
from missionc.workers import Workers


def _square(x: int) -> int:
    return x * x


def test_workers_keep_the_order_of_the_items() -> None:
    with Workers(2) as workers:
        assert workers.map(_square, list(range(7))) == [x * x for x in range(7)]
    assert Workers(1).map(_square, [3]) == [9]


@pytest.mark.parametrize("case", ["two_stations", "tiny_line"])
def test_two_jobs_give_the_bytes_of_one(case: str, tmp_path: Path) -> None:
    src = TWO_STATIONS if case == "two_stations" else tiny_line(tmp_path, 1, drones=2, length=80)
    serial = api.build(src, tmp_path / "serial").folder
    parallel = api.build(src, tmp_path / "parallel", jobs=2).folder
    assert artefacts(parallel) == artefacts(serial)


def _built() -> tuple[object, ...]:
    state = run(TWO_STATIONS, BuildContext(BuildOptions(stop_after="optimise")))
    assert state.mission and state.plan and state.trajectory and state.spec
    return state.mission, state.plan, state.trajectory, state.spec


def _shaken(traj: Trajectory, rng: np.random.Generator) -> Trajectory:
    """Waypoints pushed about: out of the workspace, into each other, over the limits."""
    drones = []
    for d in traj.drones:
        p = np.asarray(d.positions) + rng.normal(0.0, 6.0, (len(d.positions), 3))
        p[:, 2] = np.clip(p[:, 2], -3.0, 40.0)
        v = np.asarray(d.velocities) * 3.0
        rows = lambda a: tuple(tuple(float(x) for x in r) for r in a)  # noqa: E731
        drones.append(DroneTrajectory(d.drone, rows(p), rows(v)))
    return dataclasses.replace(traj, drones=tuple(drones))


def test_the_verifier_parts_give_the_whole_evaluation() -> None:
    mission, plan, traj, spec = _built()
    rng = np.random.default_rng(3)
    for trajectory in (traj, _shaken(traj, rng)):  # type: ignore[arg-type]
        signals = trajectory_signals(mission, plan, trajectory)  # type: ignore[arg-type]
        whole = evaluate(spec, signals)  # type: ignore[arg-type]
        safety = check_safety(mission, signals.times, signals.positions)  # type: ignore[arg-type]
        parts, found = evaluate_parts(mission, spec, signals)  # type: ignore[arg-type]
        assert parts == whole
        assert sorted(map(repr, found)) == sorted(map(repr, safety))
    shaken_verdict = verify(mission, plan, _shaken(traj, rng), spec)  # type: ignore[arg-type]
    assert not shaken_verdict.satisfied
    assert {d.code for d in shaken_verdict.diagnostics} >= {"MC401", "MC403", "MC406"}


def test_the_drones_a_clause_reads() -> None:
    _mission, _plan, _traj, spec = _built()
    by_kind = {c.name: formula_drones(c.formula) for c in spec.clauses}  # type: ignore[attr-defined]
    assert by_kind["dis[dw,de]"] == {"de", "dw"}
    assert by_kind["ws[dw]"] == {"dw"}
    assert by_kind["tr[w1]"] == {"de", "dw"}  # in φ, any drone may install a diverter
