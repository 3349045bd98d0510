"""The mutation fuzzer of the mission loader, shared by the default test run
(tests/foundation/test_check_fuzz.py, a few hundred cases) and `make fuzz`
(`bench_fuzz.py`, thousands of cases and builds of what `check` accepts).

A case is a fixture (valid or broken) with a few mutations, loaded with the fixtures' tower
CSVs beside it (`CSVS`), or the surveyed line with its tower CSV mutated (`mutated_csv`).
Mutations: runs deleted, tokens inserted (extreme numbers, YAML and CSV syntax, anchors and
aliases, tags, deep brackets, formula pieces, long strings, odd characters), words replaced,
lines duplicated, swapped, indented, numbers scaled, negated or zeroed.

Its outcome must be a Mission, or diagnostics each with a code that has an explain page and a
location (file, line, column), within `HANG_SECONDS`; any other exception is a traceback, a
longer run a hang.
"""

from __future__ import annotations

import re
import signal
import time
from dataclasses import dataclass
from pathlib import Path

from hypothesis import strategies as st

from missionc.check.inputs import Inputs
from missionc.check.mission_file import load_inputs
from missionc.diagnostics import Diagnostic, MissionError, explain, render_human
from missionc.ir.mission import Mission
from missionc.ir.span import Span

ROOT = Path(__file__).resolve().parents[1]
SEEDS = {
    p.relative_to(ROOT).as_posix(): p.read_text(encoding="utf-8", errors="replace")
    for p in sorted(
        [
            *(ROOT / "fixtures").glob("*.yaml"),
            *(ROOT / "fixtures" / "invalid").glob("*.yaml"),
            ROOT / "tests" / "build" / "data" / "small.yaml",
        ]
    )
}
SMALL = SEEDS["tests/build/data/small.yaml"]
GEO = SEEDS["fixtures/line_geo.yaml"]
CSVS = {
    p.name: p.read_bytes()
    for p in sorted(
        [*(ROOT / "fixtures").glob("*.csv"), *(ROOT / "fixtures" / "invalid").glob("*.csv")]
    )
}
"""The tower CSVs the fixtures name, by name: beside every case."""
GEO_CSV = "line_geo_towers.csv"

HANG_SECONDS = 5.0
"""A check that takes longer is a hang (every check here takes well under a second)."""

TOKENS = [
    "",
    "-",
    "0",
    "-1",
    "1e9",
    "1e999",
    "-1e308",
    "1e-320",
    "5e-324",
    "9" * 400,
    "nan",
    ".nan",
    ".inf",
    "-.inf",
    "0x1F",
    "0o17",
    "1_000",
    "1:30:00",
    "2001-12-14",
    "[]",
    "{}",
    "null",
    "~",
    "x",
    "'2 kg'",
    "'1e999 m'",
    "'-0 s'",
    "[1, 2]",
    "[1, 2, 3, 4]",
    ":",
    ": ",
    "- ",
    "? ",
    "\n",
    "  ",
    "\t",
    "#",
    "'",
    '"',
    "[" * 40,
    "]" * 40,
    "{" * 40,
    "---\n",
    "...\n",
    "%YAML 1.1\n",
    "rs9",
    "d__2",
    "state",
    "true",
    "'T+1'",
    "&a",
    "*a",
    "&b [1, 2, 3]",
    "*b",
    "!!python/object:os.system",
    "!!binary aGVsbG8=",
    "!!set {a, b}",
    "!!float",
    "!!int",
    "!!timestamp 2001-13-45",
    "\u00e9",
    "\u2028",
    "\ufeff",
    "\x7f",
    "x" * 3000,
    "not " * 60,
    " and z(d1) <= 13",
    "always[0, T] ",
    "eventually[0, 1e999] ",
    "z(d1) <= 1e999 - 1e999",
    "dist(d1, d1)",
    "in(d1, rs1)",
    "until[0, 5] ",
    "(" * 50,
    ")" * 50,
]

SCALES = ["0", "-{}", "{}e12", "{}e-12", "{}e300", "{}e-300", "{}0000000000", "1e308"]
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])")


def _delete(text: str, data: st.DataObject) -> str:
    pos = data.draw(st.integers(0, len(text)))
    end = min(len(text), pos + data.draw(st.integers(1, 12)))
    return text[:pos] + text[end:]


def _insert(text: str, data: st.DataObject) -> str:
    pos = data.draw(st.integers(0, len(text)))
    return text[:pos] + data.draw(st.sampled_from(TOKENS)) + text[pos:]


def _replace_word(text: str, data: st.DataObject) -> str:
    words = text.split(" ")
    i = data.draw(st.integers(0, len(words) - 1))
    words[i] = data.draw(st.sampled_from(TOKENS))
    return " ".join(words)


def _lines(text: str, data: st.DataObject) -> str:
    lines = text.split("\n")
    i = data.draw(st.integers(0, len(lines) - 1))
    j = data.draw(st.integers(0, len(lines) - 1))
    kind = data.draw(st.integers(0, 3))
    if kind == 0:  # duplicate a line
        lines.insert(i, lines[i])
    elif kind == 1:  # swap two lines
        lines[i], lines[j] = lines[j], lines[i]
    elif kind == 2:  # indent or dedent a line
        lines[i] = "  " + lines[i] if data.draw(st.booleans()) else lines[i][2:]
    else:  # repeat a block many times
        lo, hi = sorted((i, j))
        lines[hi:hi] = lines[lo : hi + 1] * data.draw(st.integers(1, 30))
    return "\n".join(lines)


def mutate_number(text: str, data: st.DataObject) -> str:
    """One number of the text scaled, negated, zeroed or pushed to the float's ends."""
    found = list(_NUMBER.finditer(text))
    if not found:
        return text
    m = data.draw(st.sampled_from(found))
    value = data.draw(st.sampled_from(SCALES)).format(m.group().lstrip("-"))
    return text[: m.start()] + value + text[m.end() :]


MUTATIONS = (_delete, _insert, _replace_word, _lines, mutate_number)
CSV_TOKENS = [",", ";", "\t", '"', "\n", "#", "\ufeff", "1e999", "nan", "-91", "181", "'", "m"]


@st.composite
def mutated_csv(draw: st.DrawFn) -> dict[str, bytes]:
    """The surveyed line's tower CSV with one to four mutations (CSV syntax among the
    tokens), with the other CSVs."""
    data = draw(st.data())
    text = CSVS[GEO_CSV].decode("utf-8")
    for _ in range(draw(st.integers(1, 4))):
        if draw(st.booleans()):
            pos = draw(st.integers(0, len(text)))
            text = text[:pos] + draw(st.sampled_from(CSV_TOKENS)) + text[pos:]
        else:
            text = draw(st.sampled_from(MUTATIONS))(text, data)
    return {**CSVS, GEO_CSV: text.encode("utf-8", errors="surrogatepass")}


@st.composite
def mutated(draw: st.DrawFn, seeds: tuple[str, ...] = tuple(SEEDS.values())) -> str:
    """A seed with one to four mutations."""
    data = draw(st.data())
    text = draw(st.sampled_from(seeds))
    for _ in range(draw(st.integers(1, 4))):
        text = draw(st.sampled_from(MUTATIONS))(text, data)
    return text


class Hang(Exception):
    """A check ran longer than `HANG_SECONDS`."""


def _in_time(start: float) -> float:
    seconds = time.perf_counter() - start
    if seconds > HANG_SECONDS:
        raise Hang(f"{seconds:.1f} s")
    return seconds


def _alarm(_signum: int, _frame: object) -> None:
    raise Hang


@dataclass(frozen=True)
class Outcome:
    mission: Mission | None
    codes: tuple[str, ...]
    seconds: float


class TextInputs(Inputs):
    """The inputs of a case: the mission text as `fuzz.yaml` and the files beside it."""

    def __init__(self, text: str, files: dict[str, bytes]) -> None:
        super().__init__()
        self.given = {"fuzz.yaml": text.encode("utf-8", errors="surrogatepass"), **files}

    @property
    def mission_rel(self) -> str:
        return "fuzz.yaml"

    def where(self, rel: str) -> str:
        return rel

    def _read(self, rel: str, span: Span | None, unreadable: str) -> bytes:
        if rel not in self.given:
            raise MissionError([Diagnostic(unreadable, f"no file `{rel}`", span, "a case")])
        return self.given[rel]


def check_outcome(text: str, files: dict[str, bytes] | None = None) -> Outcome:
    """Load `text` with `files` beside it (the fixtures' CSVs by default): its Mission or its
    diagnostics (each asserted to carry a known code and a location, and to render). Raises
    Hang after `HANG_SECONDS`; any other exception than MissionError (a traceback)
    propagates."""
    old = signal.signal(signal.SIGALRM, _alarm)
    # again every 0.1 s after the first: an alarm that lands where it is ignored (in a
    # garbage collector's callback) is followed by the next
    signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS, 0.1)
    start = time.perf_counter()
    try:
        mission = load_inputs(TextInputs(text, CSVS if files is None else files))
        return Outcome(mission, (), _in_time(start))
    except MissionError as exc:
        seconds = _in_time(start)
        assert exc.diagnostics, "a MissionError without diagnostics"
        for d in exc.diagnostics:
            assert explain(d.code) is not None, f"{d.code} has no explain page"
            assert d.span is not None and d.span.line >= 1 and d.span.column >= 1, (
                f"{d.code} without a location: {d.message}"
            )
        render_human(exc.diagnostics, exc.sources)
        return Outcome(None, tuple(d.code for d in exc.diagnostics), seconds)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
