"""Running the trajectory stage's NLPs: in worker processes, and through the build cache.

Input: `SolveTask`s (each NLP's whole input, `solve_task.py`) and the function that solves
one. Output: their `GroupSolution`s in task order. `GroupRunner.solve` looks each task up in
the cache under the sha256 of the code version and of the task, solves the tasks it does not
find in its `Workers` (spawned processes when `jobs` > 1) and stores what they return. Solving
a task is deterministic (IPOPT with an iteration limit, no time limit), so a solution read
from the cache, one solved in a worker and one solved here are the same numbers: a build does
not depend on the number of jobs, the order workers finish in or what the cache held.

An entry is numpy arrays and JSON read without pickle: a damaged entry is refused by its
sha256 (`missionc.cache.store`), never executed, and whatever a solution says is checked by
the verifier, which is never cached.
"""

from __future__ import annotations

import io
import json
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from missionc.cache import Cache, code_version, digest
from missionc.ir.trajectory import SolverReport
from missionc.trajectory.epigraph import GroupSolution
from missionc.trajectory.solve_task import SolveTask
from missionc.workers import SERIAL, Workers

NAMESPACE = "trajectory_group"
FORMAT = 1


def task_key(task: SolveTask) -> str:
    """The cache key of a task's solution."""
    return digest(NAMESPACE, FORMAT, code_version(), task)


def encode(sol: GroupSolution) -> bytes:
    """A solution as an .npz of its arrays and a JSON record of the rest."""
    meta = {
        "drones": list(sol.drones),
        "rho": sol.rho.hex(),
        "report": {
            "name": sol.report.name,
            "status": sol.report.status,
            "success": sol.report.success,
            "iterations": sol.report.iterations,
            "objective": sol.report.objective.hex(),
        },
        "bottleneck": list(sol.bottleneck),
        "seconds": sol.seconds.hex(),
    }
    arrays: dict[str, np.ndarray[Any, Any]] = {
        "meta": np.frombuffer(json.dumps(meta, sort_keys=True).encode(), dtype=np.uint8)
    }
    for k, d in enumerate(sol.drones):
        arrays[f"p{k}"] = sol.positions[d]
        arrays[f"v{k}"] = sol.velocities[d]
    buf = io.BytesIO()
    np.savez(buf, allow_pickle=False, **arrays)
    return buf.getvalue()


def decode(payload: bytes, task: SolveTask) -> GroupSolution | None:
    """The solution of `encode`, or None when the payload is not one for `task`."""
    try:
        with np.load(io.BytesIO(payload), allow_pickle=False) as z:
            meta = json.loads(z["meta"].tobytes())
            drones = tuple(meta["drones"])
            if drones != task.group:
                return None
            pos = {d: np.array(z[f"p{k}"], dtype=np.float64) for k, d in enumerate(drones)}
            vel = {d: np.array(z[f"v{k}"], dtype=np.float64) for k, d in enumerate(drones)}
        r = meta["report"]
        report = SolverReport(
            name=str(r["name"]),
            status=str(r["status"]),
            success=bool(r["success"]),
            iterations=int(r["iterations"]),
            objective=float.fromhex(r["objective"]),
        )
        shape = next(iter(task.start.values()))[0].shape
        if any(a.shape != shape for a in (*pos.values(), *vel.values())):
            return None
        return GroupSolution(
            drones,
            pos,
            vel,
            float.fromhex(meta["rho"]),
            report,
            tuple(str(b) for b in meta["bottleneck"]),
            float.fromhex(meta["seconds"]),
        )
    except (ValueError, KeyError, TypeError, OSError):
        return None


class GroupRunner:
    """Solves tasks in `workers`, through `cache` when one is given."""

    def __init__(self, workers: Workers = SERIAL, cache: Cache | None = None) -> None:
        self.workers = workers
        self.cache = cache

    def solve(
        self, tasks: Sequence[SolveTask], fn: Callable[[SolveTask], GroupSolution]
    ) -> list[GroupSolution]:
        """The solution of every task, in order: from the cache, else from `fn` in workers."""
        cache = self.cache
        keys = [task_key(t) for t in tasks] if cache is not None else []
        found: list[GroupSolution | None] = [None] * len(tasks)
        if cache is not None:
            for i, (task, key) in enumerate(zip(tasks, keys, strict=True)):
                payload = cache.get(NAMESPACE, key)
                found[i] = None if payload is None else decode(payload, task)
                if payload is not None and found[i] is None:
                    cache.refuse(NAMESPACE)
        todo = [i for i, s in enumerate(found) if s is None]
        for i, sol in zip(todo, self.workers.map(fn, [tasks[i] for i in todo]), strict=True):
            found[i] = sol
            if cache is not None:
                cache.put(NAMESPACE, keys[i], encode(sol))
        return [s for s in found if s is not None]
