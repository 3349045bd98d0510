"""Many missions at once on a Dask cluster: a local one, or one already running.

Input: the missions to build (each read here, by the client, into an `api.Source`), the
build's options, the cache folder, and a scheduler address or a number of local workers.
Output: per mission, in the order given, its `api.BuildResult` (delivered: written or
compared here) or the diagnostics that stopped it.

Each mission is one task. A worker builds it in memory from the text the client sent (so the
workers need not see the mission files) and sends its files back; the client writes them, so
the output folders need not be shared either. The cache folder is the one every task opens:
on a cluster of several machines, put it on a filesystem they share to share it (a worker that
cannot write it builds without it). A task runs its mission's stages in one process (the
cluster's workers are its parallelism), and the same mission gives the same bytes on any
worker as in a serial build. Progress: each worker reports the end of each stage of its
mission (`assign 2.0 s, 7 sorties, optimal`) on the topic `missionc-progress`, which the
client passes to `progress(mission, line)`; the client adds `done` or `failed` per mission.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from missionc import api
from missionc.cache import Cache
from missionc.diagnostics import Diagnostic, MissionError
from missionc.pipeline import BuildOptions

TOPIC = "missionc-progress"
ProgressFn = Callable[[str, str], None]


@dataclass(frozen=True)
class MissionTask:
    """One mission to build: its source, output folder, options and the cache folder."""

    source: api.Source
    out: str
    options: BuildOptions
    emit: tuple[str, ...] = ()
    contingencies: str | None = None
    cache: str | None = None


@dataclass(frozen=True)
class Failed:
    """A mission whose build stopped with diagnostics and the texts they may quote (sent
    back as data: they pickle)."""

    diagnostics: tuple[Diagnostic, ...]
    sources: Mapping[str, str] = field(default_factory=dict)


def _report(mission: str, stage: str) -> None:
    from distributed import get_worker

    try:
        get_worker().log_event(TOPIC, {"mission": mission, "stage": stage})
    except ValueError:  # not on a worker (a task run in the client for a test)
        pass


def _stage_line(stage: str, seconds: float, what: str) -> str:
    return f"{stage} {seconds:.1f} s" + (f", {what}" if what else "")


def run_task(task: MissionTask) -> api.BuildResult | Failed:
    """Build one mission in memory (on a worker): its undelivered result, or its diagnostics."""
    from missionc.replan.contingency import ContingencyMode

    name = Path(task.source.path).stem
    try:
        return api.build(
            task.source.path,
            task.out,
            options=task.options,
            emit=task.emit,
            done=lambda stage, seconds, what: _report(name, _stage_line(stage, seconds, what)),
            contingencies=ContingencyMode(task.contingencies) if task.contingencies else None,
            cache=Cache(task.cache) if task.cache else None,
            source=task.source,
            deliver=False,
        )
    except MissionError as exc:
        return Failed(exc.diagnostics, dict(exc.sources))


def _client(scheduler: str | None, workers: int) -> tuple[Any, Any]:
    """A client of the cluster at `scheduler`, or of a new local cluster of `workers`
    processes of one thread each (and that cluster, to close)."""
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=50,
    )
    return Client(cluster), cluster


def build_many(
    tasks: Sequence[MissionTask],
    *,
    scheduler: str | None = None,
    workers: int = 2,
    check_only: bool = False,
    progress: ProgressFn | None = None,
    client: Any = None,
) -> list[api.BuildResult | Failed]:
    """Build `tasks` on the cluster (see the module docstring); results in task order. A
    `client` given is used as it is (and left open): a caller's own cluster."""
    from distributed import as_completed

    report = progress or (lambda _m, _s: None)
    own = client is None
    cluster = None
    if own:
        client, cluster = _client(scheduler, workers)
    try:
        client.subscribe_topic(TOPIC, lambda event: report(event[1]["mission"], event[1]["stage"]))
        futures = [
            client.submit(run_task, t, key=f"missionc-build-{i}-{Path(t.source.path).stem}")
            for i, t in enumerate(tasks)
        ]
        index = {f.key: i for i, f in enumerate(futures)}
        outcomes: list[api.BuildResult | Failed | None] = [None] * len(tasks)
        for done in as_completed(futures):
            r = done.result()
            i = index[done.key]
            outcomes[i] = r if isinstance(r, Failed) else api.deliver_build(r, check_only)
            report(Path(tasks[i].source.path).stem, "failed" if isinstance(r, Failed) else "done")
        return [r for r in outcomes if r is not None]
    finally:
        client.unsubscribe_topic(TOPIC)
        if own:
            client.close()
        if cluster is not None:
            cluster.close()
