"""`make fuzz`: the long run of the loader's mutation fuzzer, and builds of what it accepts.

    python -m bench.bench_fuzz --checks 20000 --builds 60   (`make bench` runs the defaults)

Checks: mutations of every fixture (`fuzz_cases.mutated`) and of the surveyed line's tower
CSV (`fuzz_cases.mutated_csv`), each loaded in this process with
`fuzz_cases.check_outcome` (a traceback or a hang over `HANG_SECONDS` is recorded, not fatal).
Builds: mutations of the numbers and names of the small mission that `check` accepts, each
built by `missionc build` in a process of its own (exit 2 is a traceback, a build over
`BUILD_HANG_SECONDS` a hang; exit 1 is a diagnostic, a mission that cannot be built as
asked). Writes the counts to `bench/results/fuzz.json` and the failing inputs next to it;
fails when there was any traceback or hang.
"""

from __future__ import annotations

import argparse
import collections
import json
import re
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from bench.fuzz_cases import (
    GEO,
    GEO_CSV,
    ROOT,
    SMALL,
    TOKENS,
    Hang,
    check_outcome,
    mutate_number,
    mutated,
    mutated_csv,
)

RESULTS = ROOT / "bench" / "results"
BUILD_HANG_SECONDS = 600.0

NAMES = ["d__2", "_", "D" * 64, "x" * 64, "state_", "a1_"]


class Tally:
    def __init__(self) -> None:
        self.counts: collections.Counter[str] = collections.Counter()
        self.codes: collections.Counter[str] = collections.Counter()
        self.failures: list[dict[str, str]] = []
        self.slowest = 0.0


def _fail(t: Tally, kind: str, text: str, detail: str) -> None:
    t.counts[kind] += 1
    if len(t.failures) < 50:
        t.failures.append({"kind": kind, "input": text, "detail": detail[-4000:]})


def run_checks(n: int, t: Tally) -> None:
    mission = mutated().map(lambda m: (m, None))
    csv = mutated_csv().map(lambda f: (GEO, f))

    @settings(
        max_examples=n,
        deadline=None,
        database=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(st.integers(0, 3).flatmap(lambda k: csv if k == 0 else mission))  # CSV: one in 4
    def one(case: tuple[str, dict[str, bytes] | None]) -> None:
        text, files = case
        shown = (
            text if files is None else "tower CSV:\n" + files[GEO_CSV].decode("utf-8", "replace")
        )
        t.counts["inputs"] += 1
        t.counts["tower CSV mutated"] += files is not None
        try:
            o = check_outcome(text, files)
        except Hang:
            _fail(t, "hangs", shown, "over the hang threshold")
            return
        except Exception:
            _fail(t, "tracebacks", shown, traceback.format_exc())
            return
        t.slowest = max(t.slowest, o.seconds)
        t.counts["missions" if o.mission else "diagnostics"] += 1
        t.codes.update(set(o.codes))

    one()


@st.composite
def build_case(draw: st.DrawFn) -> str:
    data = draw(st.data())
    text = SMALL
    for _ in range(draw(st.integers(1, 3))):
        if draw(st.integers(0, 4)) == 0:
            text = text.replace("d2", draw(st.sampled_from(NAMES)))
        else:
            text = mutate_number(text, data)
    return text


def run_builds(n: int, t: Tally, attempts: int) -> None:
    """Build up to `n` mutations that `check` accepts (of at most `attempts` tried)."""
    if n <= 0:
        return
    work = Path(tempfile.mkdtemp(prefix="missionc-fuzz-"))

    @settings(
        max_examples=attempts,
        deadline=None,
        database=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(build_case())
    def one(text: str) -> None:
        if t.counts["inputs"] >= n:
            return
        try:
            if check_outcome(text).mission is None:
                t.counts["rejected by check"] += 1
                return
        except Hang:
            _fail(t, "hangs", text, "check over the hang threshold")
            return
        except Exception:
            _fail(t, "tracebacks", text, traceback.format_exc())
            return
        t.counts["inputs"] += 1
        case = work / f"case{t.counts['inputs']}"
        case.mkdir()
        (case / "m.yaml").write_text(text, encoding="utf-8")
        start = time.perf_counter()
        try:
            r = subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "missionc.cli",
                    "build",
                    str(case / "m.yaml"),
                    "-o",
                    str(case / "out"),
                ],
                capture_output=True,
                text=True,
                timeout=BUILD_HANG_SECONDS,
                cwd=ROOT,
                env={"CI": "true", "PATH": "/usr/bin:/bin"},
            )
        except subprocess.TimeoutExpired:
            _fail(t, "hangs", text, f"build over {BUILD_HANG_SECONDS:g} s")
            return
        t.slowest = max(t.slowest, time.perf_counter() - start)
        if r.returncode == 0:
            t.counts["built"] += 1
        elif r.returncode == 1:
            t.counts["diagnostics"] += 1
            t.codes.update(set(re.findall(r"error\[(MC\d{3})\]", r.stderr)))
        else:
            _fail(t, "tracebacks", text, r.stderr)

    one()


def main(argv: list[str] | None = None) -> None:
    """The run with the counts of `argv` (the defaults under `python -m bench.run`); raises
    RuntimeError when any input ended in a traceback or a hang."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checks", type=int, default=20000)
    ap.add_argument("--builds", type=int, default=60)
    args = ap.parse_args(argv or [])
    checks, builds = Tally(), Tally()
    start = time.perf_counter()
    if args.checks > 0:
        run_checks(args.checks, checks)
    print(f"checks: {dict(checks.counts)} in {time.perf_counter() - start:.0f} s", flush=True)
    start = time.perf_counter()
    run_builds(args.builds, builds, attempts=args.builds * 20)
    print(f"builds: {dict(builds.counts)} in {time.perf_counter() - start:.0f} s", flush=True)
    report = {
        name: {
            "inputs": t.counts["inputs"],
            "tracebacks": t.counts["tracebacks"],
            "hangs": t.counts["hangs"],
            "outcomes": {k: v for k, v in sorted(t.counts.items()) if k not in ("inputs",)},
            "codes": dict(sorted(t.codes.items())),
            "slowest_s": round(t.slowest, 2),
        }
        for name, t in (("check", checks), ("build", builds))
    }
    report["tokens"] = len(TOKENS)  # type: ignore[assignment]
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "fuzz.json").write_text(json.dumps(report, indent=2) + "\n")
    failures = checks.failures + builds.failures
    (RESULTS / "fuzz-failures.json").write_text(json.dumps(failures, indent=2) + "\n")
    print(json.dumps(report, indent=2))
    if failures:
        raise RuntimeError(f"{len(failures)} inputs ended in a traceback or a hang")


if __name__ == "__main__":
    main(sys.argv[1:])
