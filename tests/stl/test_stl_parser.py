"""Parser of the STL expression language: shapes, precedence, spans, errors, round-trips."""

from __future__ import annotations

import random

import pytest

from missionc.diagnostics import MissionError
from missionc.ir import formula as fa
from missionc.ir.span import Span
from missionc.syntax.formula_parser import check_formula, children, parse_formula, unparse

LINE, COL = 7, 15  # where the formula text starts in the (pretend) mission file


def locate(start: int, end: int) -> Span:
    return Span("m.yaml", LINE, COL + start, LINE, COL + end)


def parse(text: str, horizon: float = 100.0) -> fa.Formula:
    return parse_formula(text, locate, horizon)


def shape(f: fa.Formula | fa.Expr) -> object:
    """Structure without spans, for comparisons."""
    if isinstance(f, fa.Const):
        return f.value
    if isinstance(f, fa.Signal):
        return (f.kind.value, f.drones)
    if isinstance(f, fa.Arith):
        return (f.op.value, shape(f.left), shape(f.right))
    if isinstance(f, fa.Compare):
        return (f.op.value, shape(f.left), shape(f.right))
    if isinstance(f, fa.InRegion):
        return ("in", f.drone, f.region)
    if isinstance(f, fa.BoolConst):
        return f.value
    itv = getattr(f, "interval", None)
    head: tuple[object, ...] = (type(f).__name__,)
    if itv is not None:
        head += ((itv.lo, itv.hi),)
    return head + tuple(shape(c) for c in children(f))


def test_fixture_formula() -> None:
    f = parse("always[0, T] (z(d1) <= 13 and z(d2) <= 13)", horizon=120.0)
    assert shape(f) == (
        "Always",
        (0.0, 120.0),
        ("And", ("<=", ("z", ("d1",)), 13.0), ("<=", ("z", ("d2",)), 13.0)),
    )


@pytest.mark.parametrize(
    ("text", "same_as"),
    [
        ("not a(d1) > 0 and b(d1) > 0", "(not a(d1) > 0) and b(d1) > 0"),
        ("p(d1) > 0 or q(d1) > 0 and r(d1) > 0", "p(d1) > 0 or (q(d1) > 0 and r(d1) > 0)"),
        (
            "x(d1) > 0 implies y(d1) > 0 implies z(d1) > 0",
            "x(d1) > 0 implies (y(d1) > 0 implies z(d1) > 0)",
        ),
        ("x(d1) > 0 or y(d1) > 0 implies z(d1) > 0", "(x(d1) > 0 or y(d1) > 0) implies z(d1) > 0"),
        ("always[0, 5] x(d1) > 0 and y(d1) > 0", "(always[0, 5] x(d1) > 0) and y(d1) > 0"),
        (
            "x(d1) > 0 until[0, 5] y(d1) > 0 and z(d1) > 0",
            "(x(d1) > 0 until[0, 5] y(d1) > 0) and z(d1) > 0",
        ),
        (
            "x(d1) > 0 until[0, 5] y(d1) > 0 until[1, 2] z(d1) > 0",
            "x(d1) > 0 until[0, 5] (y(d1) > 0 until[1, 2] z(d1) > 0)",
        ),
        ("x(d1) + 2 * y(d1) - 1 < 3", "(x(d1) + (2 * y(d1))) - 1 < 3"),
        ("-x(d1) * 2 < -3", "(0 - x(d1)) * 2 < -3"),
        ("eventually[0, T - 10] in(d1, rs1)", "eventually[0, 90] in(d1, rs1)"),
    ],
)
def test_precedence(text: str, same_as: str) -> None:
    # signals a/b/p/q/r are not known: use x/y/z everywhere through a substitution
    sub = {"a(": "x(", "b(": "y(", "p(": "x(", "q(": "y(", "r(": "z("}
    for k, v in sub.items():
        text, same_as = text.replace(k, v), same_as.replace(k, v)
    assert shape(parse(text)) == shape(parse(same_as))


def test_spans_point_at_the_text() -> None:
    text = "always[0, 10] (z(d1) <= 13 and dist(d1, d2) >= 2)"
    f = parse(text)
    assert isinstance(f, fa.Always)
    assert f.span.column == COL and f.span.end_column == COL + len(text)
    assert f.interval.span.column == COL + text.index("[")
    inner = f.child
    assert isinstance(inner, fa.And)
    cmp2 = inner.children[1]
    assert isinstance(cmp2, fa.Compare)
    assert cmp2.left.span.column == COL + text.index("dist")
    assert cmp2.right.span.column == COL + text.rindex("2")


def test_in_region_spans() -> None:
    text = "eventually[0, 5] in(d1, rs9)"
    f = parse(text)
    assert isinstance(f, fa.Eventually) and isinstance(f.child, fa.InRegion)
    diags = check_formula(f, ["d1"], ["rs1"], 100.0)
    assert [d.code for d in diags] == ["MC201"]
    assert diags[0].span is not None and diags[0].span.column == COL + text.index("rs9")
    assert diags[0].hint == "did you mean `rs1`?"


@pytest.mark.parametrize(
    ("text", "offset"),
    [
        ("always[0, 3]", 12),
        ("x(d1) < ", 7),
        ("x(d1) + 3", 9),
        ("(x(d1) < 3", 10),
        ("x(d1) < 3 $", 10),
        ("always(0, 3) x(d1) < 1", 6),
        ("x(d1) < 3 and", 13),
        ("in(d1 rs1)", 6),
    ],
)
def test_syntax_errors_are_mc104_with_location(text: str, offset: int) -> None:
    with pytest.raises(MissionError) as exc:
        parse(text)
    (d,) = exc.value.diagnostics
    assert d.code == "MC104"
    assert d.span is not None and d.span.line == LINE and d.span.column == COL + offset
    assert "expected" in d.message


def test_unknown_signal_is_mc211() -> None:
    with pytest.raises(MissionError) as exc:
        parse("always[0, 5] hight(d1) < 3")
    (d,) = exc.value.diagnostics
    assert d.code == "MC211" and d.hint is not None and "speed" in d.hint
    assert d.span is not None and d.span.column == COL + 13


def test_checker_type_errors() -> None:
    bad = {
        "dist(d1, d1) > 1": "MC211",
        "dist(d1) > 1": "MC211",
        "z(d1, d2) > 1": "MC211",
        "payload(d1) + x(d1) > 1": "MC211",
        "z(d7) > 1": "MC201",
    }
    for text, code in bad.items():
        diags = check_formula(parse(text), ["d1", "d2"], [], 100.0)
        assert [d.code for d in diags] == [code], text
    assert check_formula(parse("payload(d1) >= 1"), ["d1"], [], 100.0) == []
    assert check_formula(parse("2 <= payload(d1)"), ["d1"], [], 100.0) == []


def test_horizon_checks_nested_intervals() -> None:
    ok = parse("always[0, T - 10] eventually[0, 10] z(d1) > 1")
    assert check_formula(ok, ["d1"], [], 100.0) == []
    text = "always[0, T - 5] eventually[0, 10] z(d1) > 1"
    diags = check_formula(parse(text), ["d1"], [], 100.0)
    assert [d.code for d in diags] == ["MC208"]
    assert diags[0].span is not None and diags[0].span.column == COL + text.index("[0, 10]")
    assert "105" in diags[0].message
    for text in ("always[5, 2] z(d1) > 1", "always[-1, 2] z(d1) > 1"):
        assert [d.code for d in check_formula(parse(text), ["d1"], [], 100.0)] == ["MC208"]
    until = parse("z(d1) > 1 until[0, T] z(d1) > 2")
    assert check_formula(until, ["d1"], [], 100.0) == []
    until = parse("z(d1) > 1 until[0, T] eventually[0, 1] z(d1) > 2")
    assert [d.code for d in check_formula(until, ["d1"], [], 100.0)] == ["MC208"]


# ------------------------------------------------------------------ random round-trips


def _random_expr(r: random.Random, depth: int) -> str:
    if depth == 0 or r.random() < 0.3:
        return r.choice(["x(d1)", "vz(d2)", "speed(d1)", "dist(d1, d2)", "3", "0.5", "T"])
    op = r.choice(["+", "-", "*"])
    a, b = _random_expr(r, depth - 1), _random_expr(r, depth - 1)
    text = f"{a} {op} {b}"
    return f"({text})" if r.random() < 0.5 else text


def _random_formula(r: random.Random, depth: int) -> str:
    if depth == 0 or r.random() < 0.2:
        k = r.randrange(4)
        if k == 0:
            return r.choice(["true", "false"])
        if k == 1:
            return "in(d1, rs1)"
        return f"{_random_expr(r, 2)} {r.choice(['<', '<=', '>', '>='])} {_random_expr(r, 1)}"
    k = r.randrange(8)
    a = _random_formula(r, depth - 1)
    b = _random_formula(r, depth - 1)
    itv = r.choice(["[0, 5]", "[1, T - 50]", "[0.5, 2.5]"])
    text = [
        f"not {a}",
        f"{a} and {b}",
        f"{a} or {b}",
        f"{a} implies {b}",
        f"always{itv} {a}",
        f"eventually{itv} {a}",
        f"{a} until{itv} {b}",
        f"({a})",
    ][k]
    return f"({text})" if r.random() < 0.5 else text


@pytest.mark.parametrize("seed", range(40))
def test_random_round_trip(seed: int) -> None:
    r = random.Random(seed)
    text = _random_formula(r, 4)
    f = parse(text)
    printed = unparse(f)
    g = parse(printed)
    assert shape(g) == shape(f), (text, printed)
    assert unparse(g) == printed


@pytest.mark.parametrize("seed", range(10))
def test_garbage_raises_only_mission_errors(seed: int) -> None:
    r = random.Random(seed)
    words = "always eventually until and or not implies in dist é".split()
    alphabet = [*"()[],+-*<>=. 0123456789Txyzd\n", *words]
    for _ in range(200):
        text = "".join(r.choice(alphabet) for _ in range(r.randint(0, 12)))
        try:
            f = parse(text)
        except MissionError as exc:
            assert exc.diagnostics and all(d.code in ("MC104", "MC211") for d in exc.diagnostics)
            assert all(d.span is not None and d.span.column >= COL for d in exc.diagnostics)
            continue
        assert parse(unparse(f)) is not None


def test_explain_pages_exist() -> None:
    from missionc.diagnostics import explain

    for code, title in (("MC104", "syntax"), ("MC208", "horizon"), ("MC211", "type")):
        page = explain(code)
        assert page is not None and page.startswith(f"# {code}: ") and title in page.lower()
