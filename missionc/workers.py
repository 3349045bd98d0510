"""Worker pools for the independent parts of a build: in this process, or in spawned ones.

Input: a top-level function and a sequence of picklable items. Output: the function's results
in the order of the items, whatever order the workers finish in, so a build never depends on
how many workers it had. `Workers(jobs)` with jobs = 1 runs in the calling process; with more
it starts `jobs` processes by spawn (CasADi/IPOPT and HiGHS are not safe to fork with threads
running), on first use, and keeps them for the build's later stages until `close`. An
exception in a worker is raised again in the caller (the first item's, in item order).
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


class Workers:
    """`jobs` workers (see the module docstring); a context manager that closes them."""

    def __init__(self, jobs: int = 1) -> None:
        if jobs < 1:
            raise ValueError("jobs must be at least 1")
        self.jobs = jobs
        self._pool: Executor | None = None

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """`[fn(x) for x in items]`, in worker processes when there are several jobs and
        several items."""
        if self.jobs == 1 or len(items) < 2:
            return [fn(x) for x in items]
        if self._pool is None:
            context = multiprocessing.get_context("spawn")
            self._pool = ProcessPoolExecutor(max_workers=self.jobs, mp_context=context)
        futures = [self._pool.submit(fn, x) for x in items]
        return [f.result() for f in futures]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> Workers:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()


SERIAL = Workers(1)
"""Every item in the calling process."""
