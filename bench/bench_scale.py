"""Benchmark of the scale features on the ten-span fixture and on many missions at once.

Every build is a `missionc build` process run under `/usr/bin/time -v` (its wall time and
the peak resident memory of its largest process), while a sampler reads the machine's load
average and the summed memory of the build's process tree every second. In one run:

- `serial`: `--jobs 1 --no-cache`, the baseline (the build as it was before worker
  processes and the cache);
- `cold`: `--jobs 2` with an empty cache;
- `warm`: the same again, nothing changed;
- `edit`: the last tower moved 2 m across the line (the diverters of one span move), with
  the warm cache, against `edit-clean`, the edited file built with `--jobs 2 --no-cache`
  (a build that fails is reported with its diagnostic);
- `many-serial` / `many-dask`: several generated one-span lines, one after the other, and
  side by side on a local Dask cluster of two workers (`--jobs 2`).

Each pair that must give the same bytes is compared file by file (all but build_results.json).
The lines: `fixtures/line_10span.yaml` (`line`) and a generated four-span line of six drones
(`generated`). Writes bench/results/scale.json and scale.md. `python -m bench.bench_scale
[line|generated|many]` runs those parts only.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import psutil

from missionc.generate import LineScenario, line_mission

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
FIXTURE = ROOT / "fixtures" / "line_10span.yaml"
LAST_TOWER = "{name: tw11, position: [2995.6, 120.7]"
LAST_TOWER_MOVED = "{name: tw11, position: [2995.6, 122.7]"
MISSIONC = [sys.executable, "-m", "missionc.cli"]


@dataclass
class Sampler:
    """Load average and the summed RSS of a process tree, sampled every `period` s."""

    pid: int
    period: float = 1.0
    loads: list[float] = field(default_factory=list)
    peak_tree_mb: float = 0.0
    _stop: threading.Event = field(default_factory=threading.Event)

    def run(self) -> None:
        while not self._stop.is_set():
            self.loads.append(os.getloadavg()[0])
            try:
                root = psutil.Process(self.pid)
                procs = [root, *root.children(recursive=True)]
                rss = 0
                for p in procs:
                    try:
                        rss += p.memory_info().rss
                    except psutil.Error:
                        pass
                self.peak_tree_mb = max(self.peak_tree_mb, rss / 2**20)
            except psutil.Error:
                pass
            self._stop.wait(self.period)

    def stop(self) -> None:
        self._stop.set()


def _timed(args: list[str], shown: str) -> dict[str, Any]:
    """Run `missionc ARGS` under /usr/bin/time -v; its wall time, memory, CPU and load
    (`shown`: the command as the results show it, without temporary paths)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as tf:
        cmd = ["/usr/bin/time", "-v", "-o", tf.name, *MISSIONC, *args]
        start = time.perf_counter()
        proc = subprocess.Popen(
            cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        sampler = Sampler(proc.pid)
        thread = threading.Thread(target=sampler.run, daemon=True)
        thread.start()
        out, err = proc.communicate()
        wall = time.perf_counter() - start
        sampler.stop()
        thread.join()
        report = Path(tf.name).read_text()
    if proc.returncode != 0:
        raise RuntimeError(f"missionc {' '.join(args)} failed:\n{out}\n{err}")

    def field_of(label: str) -> float:
        m = re.search(rf"{re.escape(label)}: ([0-9.]+)", report)
        return float(m.group(1)) if m else float("nan")

    cpu = field_of("User time (seconds)") + field_of("System time (seconds)")
    return {
        "command": shown,
        "wall_s": round(wall, 1),
        "cpu_s": round(cpu, 1),
        "peak_rss_mb": round(field_of("Maximum resident set size (kbytes)") / 1024, 1),
        "peak_tree_mb": round(sampler.peak_tree_mb, 1),
        "load_mean": round(sum(sampler.loads) / max(1, len(sampler.loads)), 2),
        "load_max": round(max(sampler.loads, default=float("nan")), 2),
    }


def _artefacts(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != "build_results.json"
    }


def _results(folder: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((folder / "build_results.json").read_text())
    return {"timings_s": data["timings_s"], "cache": data["cache"]}


def _build(name: str, src: Path, out: Path, *flags: str) -> dict[str, Any]:
    shown = f"missionc build {src.name} " + " ".join(
        "CACHE" if f.startswith("/") else f for f in flags
    )
    print(f"  {name}: {shown}", flush=True)
    row = {"case": name, **_timed(["build", str(src), "-o", str(out), *flags], shown)}
    row.update(_results(out / src.stem))
    print(f"  {name}: {row['wall_s']} s, load {row['load_mean']}", flush=True)
    return row


def _same(a: Path, b: Path) -> bool:
    return _artefacts(a) == _artefacts(b)


GENERATED = LineScenario(spans=4, drones=6, capacity=5, stations=3, seed=1)
GENERATED_TOWER = "{name: tw05, position: [1172.9, 54.6]"
GENERATED_TOWER_MOVED = "{name: tw05, position: [1172.9, 56.6]"


def _try_build(name: str, src: Path, out: Path, *flags: str) -> dict[str, Any]:
    """`_build`, or the row of a build that failed (its first diagnostic line)."""
    try:
        return _build(name, src, out, *flags)
    except RuntimeError as exc:
        first = next((ln for ln in str(exc).splitlines() if "error[" in ln), str(exc)[:200])
        print(f"  {name}: failed: {first}", flush=True)
        return {"case": name, "failed": first.split("error", 1)[-1]}


def bench_line(work: Path, src: Path, old: str, new: str) -> dict[str, Any]:
    """One line: serial baseline, cold and warm cache, one tower moved 2 m (cached against
    clean)."""
    cache = work / "cache"
    rows = [
        _build("serial", src, work / "serial", "--jobs", "1", "--no-cache"),
        _build("cold", src, work / "cold", "--jobs", "2", "--cache", str(cache)),
        _build("warm", src, work / "warm", "--jobs", "2", "--cache", str(cache)),
    ]
    edited = work / "edited" / src.name
    edited.parent.mkdir()
    text = src.read_text()
    assert text.count(old) == 1
    edited.write_text(text.replace(old, new))
    rows.append(_try_build("edit", edited, work / "edit", "--jobs", "2", "--cache", str(cache)))
    rows.append(_try_build("edit-clean", edited, work / "edit-clean", "--jobs", "2", "--no-cache"))
    name = src.stem
    same = {
        "cold = serial": _same(work / "cold" / name, work / "serial" / name),
        "warm = serial": _same(work / "warm" / name, work / "serial" / name),
    }
    if not any("failed" in r for r in rows):
        same["edit = edit-clean"] = _same(work / "edit" / name, work / "edit-clean" / name)
        same["edit != serial"] = not _same(work / "edit" / name, work / "serial" / name)
    return {"source": src.name, "rows": rows, "same_bytes": same}


def bench_fixture(work: Path) -> dict[str, Any]:
    return bench_line(work, FIXTURE, LAST_TOWER, LAST_TOWER_MOVED)


def bench_generated(work: Path) -> dict[str, Any]:
    g = line_mission(GENERATED)
    src = work / f"{g.name}.yaml"
    src.write_text(g.text)
    return bench_line(work, src, GENERATED_TOWER, GENERATED_TOWER_MOVED)


MANY = [LineScenario(spans=1, drones=2, capacity=4, seed=s, span_length=250.0) for s in (1, 2, 3)]


def bench_many(work: Path) -> dict[str, Any]:
    """Generated one-span lines, one after the other, then on a local Dask cluster."""
    sources = []
    for sc in MANY:
        g = line_mission(sc)
        path = work / "missions" / f"{g.name}.yaml"
        path.parent.mkdir(exist_ok=True)
        path.write_text(g.text)
        sources.append(path)
    files = [str(s) for s in sources]
    rows = []
    for case, out, flags in (
        ("many-serial", work / "many-serial", ["--jobs", "1", "--no-cache"]),
        ("many-dask", work / "many-dask", ["--jobs", "2", "--no-cache"]),
    ):
        shown = f"missionc build {' '.join(s.name for s in sources)} {' '.join(flags)}"
        print(f"  {case}: {shown}", flush=True)
        rows.append({"case": case, **_timed(["build", *files, "-o", str(out), *flags], shown)})
        print(f"  {case}: {rows[-1]['wall_s']} s, load {rows[-1]['load_mean']}", flush=True)
    same = all(_same(work / "many-dask" / s.stem, work / "many-serial" / s.stem) for s in sources)
    targets = [line_mission(sc).targets for sc in MANY]
    return {"rows": rows, "same_bytes": {"dask = serial": same}, "targets": targets}


def _table(rows: list[dict[str, Any]]) -> list[str]:
    stages = ("assign", "optimise", "verify", "emit", "replan", "review")
    head = "| case | wall s | CPU s | load (mean/max) | peak RSS MB | tree MB | "
    out = [head + " | ".join(stages) + " | cache hits |", "|" + "---|" * (7 + len(stages))]
    for r in rows:
        if "failed" in r:
            out.append(f"| {r['case']} | failed: {r['failed']} |" + " |" * (6 + len(stages)))
            continue
        t = r.get("timings_s", {})
        hits = r.get("cache") or {}
        hit = ", ".join(f"{k} {v}" for k, v in (hits.get("hits") or {}).items()) or "–"
        cells = [
            r["case"],
            r["wall_s"],
            r["cpu_s"],
            f"{r['load_mean']}/{r['load_max']}",
            r["peak_rss_mb"],
            r["peak_tree_mb"],
            *(round(t[s], 1) if s in t else "–" for s in stages),
            hit if r.get("cache") is not None else "no cache",
        ]
        out.append("| " + " | ".join(str(c) for c in cells) + " |")
    return out


def _line_markdown(line: dict[str, Any]) -> list[str]:
    by = {r["case"]: r for r in line["rows"]}

    def ratio(a: str, b: str) -> str:
        ok = a in by and b in by and "wall_s" in by[a] and "wall_s" in by[b]
        return f"{by[a]['wall_s'] / by[b]['wall_s']:.2f}" if ok else "–"

    same = ", ".join(f"{k}: {v}" for k, v in line["same_bytes"].items())
    return [
        f"## {line['source']}",
        "",
        *_table(line["rows"]),
        "",
        f"Ratios (one run): serial / cold {ratio('serial', 'cold')}, serial / warm "
        f"{ratio('serial', 'warm')}, edit-clean / edit {ratio('edit-clean', 'edit')}.",
        "",
        f"Same bytes: {same}.",
        "",
    ]


def _markdown(data: dict[str, Any]) -> str:
    lines = ["# Scale benchmark", "", f"Run `python -m bench.bench_scale` on {data['host']}.", ""]
    for part in ("line", "generated"):
        if part in data:
            lines += _line_markdown(data[part])
    if "many" in data:
        many = data["many"]
        by = {r["case"]: r for r in many["rows"]}
        lines += [f"## {len(MANY)} generated one-span lines ({many['targets']} diverters)", ""]
        lines += [*_table(many["rows"]), ""]
        ratio = by["many-serial"]["wall_s"] / by["many-dask"]["wall_s"]
        same = ", ".join(f"{k}: {v}" for k, v in many["same_bytes"].items())
        lines.append(f"Ratio many-serial / many-dask {ratio:.2f}; {same}.")
        lines.append("")
    lines += [
        "wall: the build process's wall time; CPU: user + system of it and its workers; load: "
        "the 1-minute load average sampled each second during the build (2 cores); peak RSS: "
        "the largest single process (`/usr/bin/time -v`); tree: the summed RSS of the build's "
        "processes, sampled each second. Stage times from build_results.json.",
        "",
    ]
    return "\n".join(lines)


PARTS = {"line": bench_fixture, "generated": bench_generated}


def main(parts: tuple[str, ...] = ("line", "generated", "many")) -> None:
    RESULTS.mkdir(exist_ok=True)
    data: dict[str, Any] = {"host": f"{os.cpu_count()} cores, load at start {os.getloadavg()}"}
    with tempfile.TemporaryDirectory(prefix="missionc-bench-scale-") as tmp:
        work = Path(tmp)
        for part, fn in PARTS.items():
            if part in parts:
                (work / part).mkdir()
                data[part] = fn(work / part)
        if "many" in parts:
            (work / "many").mkdir()
            data["many"] = bench_many(work / "many")
        shutil.rmtree(work, ignore_errors=True)
    (RESULTS / "scale.json").write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    (RESULTS / "scale.md").write_text(_markdown(data))
    print(_markdown(data))


if __name__ == "__main__":
    main(tuple(sys.argv[1:]) or ("line", "generated", "many"))
