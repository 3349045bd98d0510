"""The loader's only outcomes are a Mission or diagnostics, never another exception."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from missionc.check.mission_file import load_mission_text
from missionc.diagnostics import MissionError
from missionc.ir.mission import Mission

ROOT = Path(__file__).resolve().parents[2]
MOCKUP = (ROOT / "fixtures" / "paper_mockup.yaml").read_text(encoding="utf-8")
SMALL = (ROOT / "fixtures" / "invalid" / "MC201.yaml").read_text(encoding="utf-8")
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _outcome(text: str) -> None:
    try:
        assert isinstance(load_mission_text(text, "fuzz.yaml"), Mission)
    except MissionError as exc:
        assert exc.diagnostics
        for d in exc.diagnostics:
            assert d.code.startswith("MC")


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes(data: bytes) -> None:
    _outcome(data.decode("utf-8", errors="replace"))


_TOKENS = [
    "",
    "-",
    "0",
    "-1",
    "1e9",
    "nan",
    "[]",
    "{}",
    "null",
    "x",
    "'2 kg'",
    "[1, 2]",
    ":",
    "\n",
    "  ",
    "rs9",
    "true",
    "'T+1'",
    "&a",
    "*a",
    "!!python/object:os.system",
]


@SETTINGS
@given(st.sampled_from([MOCKUP, SMALL]), st.data())
def test_mutations_of_valid_fixtures(base: str, data: st.DataObject) -> None:
    text = base
    for _ in range(data.draw(st.integers(1, 4))):
        kind = data.draw(st.integers(0, 3))
        pos = data.draw(st.integers(0, len(text)))
        if kind == 0:  # delete a run
            end = min(len(text), pos + data.draw(st.integers(1, 12)))
            text = text[:pos] + text[end:]
        elif kind == 1:  # insert a token
            text = text[:pos] + data.draw(st.sampled_from(_TOKENS)) + text[pos:]
        elif kind == 2:  # replace a number-ish word by a token
            words = text.split(" ")
            i = data.draw(st.integers(0, len(words) - 1))
            words[i] = data.draw(st.sampled_from(_TOKENS))
            text = " ".join(words)
        else:  # duplicate a line
            lines = text.split("\n")
            i = data.draw(st.integers(0, len(lines) - 1))
            lines.insert(i, lines[i])
            text = "\n".join(lines)
    _outcome(text)
