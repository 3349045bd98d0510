"""Every input ends in a diagnostic with a location, quickly: the classes of inputs a review
found tracebacks and hangs on (deep nesting, huge numbers, negative clearances, devices,
FIFOs, alias bombs, unbounded generation, huge fleets and files), and the values `check` once
accepted that `build` could not build."""

from __future__ import annotations

import json
import os
import signal
import threading
from pathlib import Path

import pytest

from missionc.check.mission_file import load_mission, load_mission_text
from missionc.diagnostics import Diagnostic, MissionError, explain, render_human
from missionc.ir.mission import Mission
from missionc.ir.span import Span
from missionc.syntax import limits
from missionc.syntax.schema import load_schema

ROOT = Path(__file__).resolve().parents[2]
SMALL = (ROOT / "tests" / "build" / "data" / "small.yaml").read_text(encoding="utf-8")
SECONDS = 20
"""A case that takes longer than this hangs (each takes well under a second here)."""


class Hang(Exception):
    pass


def _alarm(_signum: int, _frame: object) -> None:
    raise Hang


def outcome(text: str) -> Mission | list[Diagnostic]:
    """The Mission, or the diagnostics, of `text`; a traceback or a hang fails the test."""
    assert threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(SECONDS)
    try:
        return load_mission_text(text, "m.yaml")
    except MissionError as exc:
        for d in exc.diagnostics:
            assert d.span is not None and d.span.line >= 1, d
            assert explain(d.code) is not None, d.code
        render_human(exc.diagnostics, exc.sources)
        return list(exc.diagnostics)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def errors(text: str) -> list[tuple[str, int, int, str]]:
    """(code, line, column, message) of every diagnostic of `text` (none: it checked)."""
    got = outcome(text)
    if isinstance(got, Mission):
        return []
    return [(d.code, d.span.line, d.span.column, d.message) for d in got if d.span]


def codes(text: str) -> list[str]:
    return [e[0] for e in errors(text)]


def with_section(text: str) -> str:
    return SMALL + text


def replaced(old: str, new: str) -> str:
    assert old in SMALL, old
    return SMALL.replace(old, new, 1)


LINE = """powerline:
  towers:
    - {name: ta, position: [5, 0], height: 9}
    - {name: tb, position: [35, 0], height: 9}
  wires: [{name: sw}]
  spacing: 2
  keep_clear: 1
  hold: {size: [0.5, 0.5, 0.5], above: 1}
"""


def with_line(**override: str) -> str:
    line = LINE
    for key, value in override.items():
        if f"  {key}:" in line:
            line = "\n".join(
                f"  {key}: {value}" if ln.startswith(f"  {key}:") else ln for ln in line.split("\n")
            )
        else:
            line += f"  {key}: {value}\n"
    return replaced("targets:\n", line + "targets:\n")


def requirement(formula: str) -> str:
    return with_section(f"requirements:\n  - name: r\n    formula: {json.dumps(formula)}\n")


# ------------------------------------------------------------------------------- the file


def test_the_small_mission_checks() -> None:
    assert isinstance(outcome(SMALL), Mission)


def test_nesting_deeper_than_the_limit_is_mc107_where_it_passes_it() -> None:
    depth = limits.MAX_YAML_DEPTH
    ok = with_section("description: " + "[" * (depth - 1) + "]" * (depth - 1) + "\n")
    assert "MC107" not in codes(ok)
    deep = with_section("description: " + "[" * 500 + "]" * 500 + "\n")
    [(code, line, col, _)] = errors(deep)
    assert code == "MC107" and line == SMALL.count("\n") + 1 and col == len("description: ") + depth


def test_nesting_beyond_the_yaml_parser_s_own_bound_is_mc107() -> None:
    """libyaml scans a flow collection ahead and stops at 1,000 levels itself."""
    [(code, *_)] = errors(with_section("description: " + "[" * 100_000 + "]" * 100_000 + "\n"))
    assert code == "MC107"


def test_an_alias_bomb_is_mc107_without_expanding_it() -> None:
    bomb = "x:\n  a0: &a0 [x, x, x, x, x, x, x, x, x]\n"
    for i in range(1, 10):
        bomb += f"  a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]\n"
    [(code, _, _, message)] = errors(bomb + SMALL)
    assert code == "MC107" and "aliases expanded" in message
    deep_alias = "x:\n  a: &a " + "[" * 20 + "]" * 20 + "\n  b: " + "[" * 20 + "*a" + "]" * 20
    assert codes(deep_alias + "\n" + SMALL) == ["MC107"]


def test_an_alias_that_repeats_a_value_once_is_fine() -> None:
    text = replaced(
        "max_velocity: 2, max_acceleration: 1}", "max_velocity: &v 2, max_acceleration: 1}"
    )
    text = text.replace("max_velocity: 2,", "max_velocity: *v,")
    assert isinstance(outcome(text), Mission)


def test_many_unknown_keys_end_in_capped_diagnostics() -> None:
    text = SMALL + "".join(f"k{i}: 0\n" for i in range(20_000))
    found = outcome(text)
    assert isinstance(found, list)
    assert len(found) == limits.MAX_DIAGNOSTICS + 1
    assert found[-1].code == "MC107" and "19,900 more" in found[-1].message.replace(
        "19900", "19,900"
    )


def test_a_file_larger_than_the_limit_is_mc107() -> None:
    text = SMALL + "#" * limits.MAX_FILE_BYTES
    assert codes(text) == ["MC107"]


def _load(path: Path) -> list[tuple[str, str]]:
    try:
        load_mission(path)
    except MissionError as exc:
        return [(d.code, d.message) for d in exc.diagnostics]
    return []


def test_only_regular_files_are_read(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    [(code, message)] = _load(fifo)  # opened without blocking: no writer needed
    assert code == "MC105" and "FIFO" in message
    [(code, message)] = _load(Path("/dev/zero"))
    assert code == "MC105" and "character device" in message
    [(code, message)] = _load(tmp_path)
    assert code == "MC105" and "folder" in message
    big = tmp_path / "big.yaml"
    big.write_bytes(b"#" * (limits.MAX_FILE_BYTES + 1))
    [(code, message)] = _load(big)
    assert code == "MC107" and "larger than" in message
    [(code, _)] = _load(tmp_path / "missing.yaml")
    assert code == "MC105"


def test_a_binary_file_is_not_quoted(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(b"mission: x\x00secret line\n")
    with pytest.raises(MissionError) as err:
        load_mission(path)
    assert [d.code for d in err.value.diagnostics] == ["MC101"]
    assert err.value.sources == {}
    assert "secret" not in render_human(err.value.diagnostics, err.value.sources)


def test_diagnostics_quote_only_the_sources_they_were_given(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("password=hunter2\n")
    d = Diagnostic("MC101", "somewhere", Span(str(secret), 1, 1), "hint")
    assert "hunter2" not in render_human([d], {})
    assert "hunter2" in render_human([d], {str(secret): secret.read_text()})
    long = "x" * 100_000
    quoted = render_human([Diagnostic("MC101", "m", Span("f", 1, 50_000), "h")], {"f": long})
    assert len(quoted) < 500


# ---------------------------------------------------------------------------- the numbers


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("horizon: 120", "horizon: " + "9" * 310),
        ("lat: 50.0", "lat: .nan"),
        ("alt: 10.0", "alt: .inf"),
        ("capacity: 2,", "capacity: 1" + "0" * 400 + ","),
        ("separation: 1.0", "separation: !!float 1e999"),
    ],
    ids=["310-digit integer", "nan latitude", "inf altitude", "capacity 10^400", "1e999"],
)
def test_numbers_that_are_not_finite_floats_are_mc103_where_written(old: str, new: str) -> None:
    text = replaced(old, new)
    [(code, line, col, _)] = errors(text)
    written = text.index(new)
    value = written + len(new.split(": ", 1)[0]) + 2
    assert code == "MC103"
    assert line == text[:value].count("\n") + 1
    assert col == value - text.rfind("\n", 0, value)


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("max: [40, 10, 20]}", "max: [1e300, 10, 20]}"),
        ("horizon: 120", "horizon: 1e12"),
        ("max_velocity: 2,", "max_velocity: 1e6,"),
        ("max_acceleration: 1}", "max_acceleration: '1e9 g'}"),
    ],
    ids=["length", "time", "speed", "acceleration"],
)
def test_quantities_beyond_their_dimension_are_mc103(old: str, new: str) -> None:
    assert "MC103" in codes(replaced(old, new))


def test_a_tower_a_long_way_off_is_mc103_and_nothing_is_generated() -> None:
    [(code, _, _, message)] = errors(with_line().replace("[35, 0]", "[1e300, 0]"))
    assert code == "MC103" and "beyond the largest length" in message


# -------------------------------------------------------------------------- the power line


def test_a_negative_clearance_is_mc217_at_the_clearance() -> None:
    text = with_line(clearance="-1")
    [(code, line, _, message)] = errors(text)
    assert code == "MC217" and "clearance" in message
    assert line == text[: text.index("clearance: -1")].count("\n") + 1


def test_a_wire_piece_that_is_not_positive_is_mc217() -> None:
    assert codes(with_line(wire_piece="0")) == ["MC217"]


@pytest.mark.parametrize("spacing", ["1e-12", "0.001", "5e-324"])
def test_a_tiny_spacing_is_mc240_before_anything_is_generated(spacing: str) -> None:
    text = with_line(spacing=spacing)
    found = errors(text)
    assert found and all(code == "MC240" for code, *_ in found)
    assert found[0][1] == text[: text.index(f"spacing: {spacing}")].count("\n") + 1


@pytest.mark.parametrize("floor", [-5.0, 0.0, 100.0])
@pytest.mark.parametrize("piece", [5.0, None])
def test_the_generated_counts_are_the_counts_generated(floor: float, piece: float | None) -> None:
    from missionc.check import powerline

    m = load_mission(ROOT / "fixtures" / "line_1span.yaml")
    assert m.powerline is not None
    conductors = tuple(
        powerline.WireSpec(name, lateral, -below, 2.0, phase=True)
        for name, lateral, below in powerline.DEFAULT_CONDUCTORS
    )
    spec = powerline.LineSpec(
        m.powerline.towers,
        (powerline.WireSpec("sw", 0, 0, 3),),
        10.0,
        10.0,
        (1.0, 1.0, 0.8),
        1.5,
        0.0,
        0.5,
        piece,
        conductors,
        floor=floor,
    )
    sizes = powerline.sizes(spec)
    line = powerline.generate(spec)
    assert sizes.targets == len(line.targets)
    assert sizes.obstacles == len(line.obstacles)
    assert sizes.wire_points == sum(len(w.points) for w in line.powerline.wires)


# ------------------------------------------------------------------------------ formulas


def test_deep_formulas_are_mc108_and_long_chains_are_fine() -> None:
    [(code, _, _, message)] = errors(requirement("not " * 900 + "z(d1) <= 3"))
    assert code == "MC108" and "deep" in message
    assert codes(requirement(" and ".join(["z(d1) <= 13"] * 250))) == []
    assert codes(requirement(" or ".join(["z(d1) <= 13"] * 250))) == []
    assert codes(requirement("z(d1) <= " + "-" * 1000 + "1")) == ["MC108"]
    assert codes(requirement("(" * 900 + "z(d1) <= 13" + ")" * 900)) == []


def test_a_formula_longer_than_the_limit_is_mc108() -> None:
    assert codes(requirement(" and ".join(["z(d1) <= 13"] * 1000))) == ["MC108"]


@pytest.mark.parametrize(
    "formula",
    [
        "always[0, 1e999] z(d1) <= 3",
        "always[0, 10] z(d1) <= 1e999 - 1e999",
        "always[0, 10] z(d1) <= 1e5 * 1e5 * 1e5",
        "always[0, 10] z(d1) <= 2e6",
    ],
)
def test_formula_numbers_that_are_not_finite_or_too_large_are_mc103(formula: str) -> None:
    found = errors(requirement(formula))
    assert found and {code for code, *_ in found} == {"MC103"}


# ------------------------------------------------------------------------------- names


def test_the_name_pattern_is_one_and_matched_whole() -> None:
    name = load_schema()["$defs"]["name"]
    assert name["pattern"] == f"^{limits.NAME.pattern}$"
    assert name["maxLength"] == limits.MAX_NAME_LENGTH
    assert limits.is_name("d_2") and not limits.is_name("d2\n") and not limits.is_name("2d")
    assert codes(replaced("name: d2,", 'name: "d2\\n",')) == ["MC102"]
    assert codes(replaced("mission: small", "mission: " + "m" * 300)) == ["MC102"]
    assert codes(replaced("name: d2,", "name: " + "d" * 64 + ",")) == []


def test_a_drone_named_like_a_folder_of_the_build_is_mc241() -> None:
    assert codes(replaced("name: d2,", "name: pictures,")) == ["MC241"]


def test_too_many_drones_is_mc240_at_the_drones() -> None:
    drones = "".join(
        f"  - {{name: d{i}, start: rs1, capacity: 2, max_velocity: 2, max_acceleration: 1}}\n"
        for i in range(2000)
    )
    text = (
        SMALL.split("drones:\n")[0] + "drones:\n" + drones + "timing:" + SMALL.split("timing:")[1]
    )
    [(code, line, _, message)] = errors(text)
    assert code == "MC240" and "2,000 drones" in message
    assert line == text[: text.index("drones:")].count("\n") + 1


# ----------------------------------------------------------- what build could not build


@pytest.mark.parametrize(
    ("old", "new", "code"),
    [
        ("refill: 5}", "refill: 5, period: 1e-300, sample: 1e-300}", "MC214"),
        ("refill: 5}", "refill: 5, period: 1, sample: 5e-324}", "MC214"),
        ("refill: 5}", "refill: 5, period: 10, sample: 0.002}", "MC214"),
        ("horizon: 120,", "horizon: 9e6,", "MC214"),
        ("capacity: 2,", "capacity: 5000,", "MC207"),
        ("safety:", "export: {path_tolerance: 0.001}\nsafety:", "MC503"),
        ("safety:", "export: {cruise_speed: -1}\nsafety:", "MC219"),
        ("safety:", "solver: {trajectory: {max_iter: 10000000000}}\nsafety:", "MC103"),
        ("max_acceleration: 1}", "max_acceleration: 1e-300}", "MC219"),
        ("max_velocity: 2,", "max_velocity: [2, 2, 0.001],", "MC219"),
    ],
    ids=[
        "sample 1e-300",
        "sample subnormal",
        "5000 samples a period",
        "a horizon of millions of samples",
        "capacity 5000",
        "path tolerance below what files hold",
        "negative cruise speed",
        "max_iter beyond a C int",
        "an acceleration of 1e-300 (its leg times overflowed the assignment)",
        "a climb of 1 mm/s",
    ],
)
def test_values_build_would_reject_are_rejected_at_check(old: str, new: str, code: str) -> None:
    assert code in codes(replaced(old, new))


def test_the_nlp_is_named_from_drone_indices() -> None:
    """`d__2` is a valid mission name but not a CasADi function name: the NLP is named from
    the drones' indices (tests/build builds such a mission)."""
    from missionc.trajectory.epigraph import solver_name

    m = outcome(replaced("name: d2,", "name: d__2,"))
    assert isinstance(m, Mission)
    assert solver_name(m, ("d1", "d__2")) == "nlp_0_1"


@pytest.mark.parametrize("value", ["!!float", "!!int", "!!bool", "!!int _", "!!bool x", '!!int ""'])
def test_a_tagged_value_yaml_cannot_construct_is_mc101(value: str) -> None:
    """PyYAML's constructors raise IndexError, KeyError on these (found by `make fuzz`)."""
    assert codes(SMALL.replace("mission: small", f"mission: {value}")) == ["MC101"]
