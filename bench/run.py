"""Run every benchmark module (`bench/bench_*.py`) in turn; figures go to bench/results/.

`python -m bench.run [NAME ...]` runs only the named ones (e.g. `stl assign`). Last, the
scaling plot bench/results/scale.svg is redrawn from the result files (`bench/scale_plot.py`).
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    names = sorted(p.stem for p in HERE.glob("bench_*.py"))
    if argv:
        names = [n for n in names if n.removeprefix("bench_") in argv or n in argv]
    (HERE / "results").mkdir(exist_ok=True)
    failed = []
    for name in names:
        start = time.perf_counter()
        print(f"== {name}", flush=True)
        try:
            importlib.import_module(f"bench.{name}").main()
        except Exception as exc:  # report and go on with the other benchmarks
            failed.append(name)
            print(f"{name} failed: {exc!r}", flush=True)
        print(f"== {name} took {time.perf_counter() - start:.1f} s", flush=True)
    from bench.scale_plot import main as draw_scale_plot

    print(f"== scaling plot: {draw_scale_plot()}", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
