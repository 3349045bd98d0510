"""Parser, printer and checker of the STL expression language of extra requirements.

`parse_formula(text, locate, horizon) -> Formula` turns the text of one `formula:` into the
typed AST of `missionc.ir.formula` (every node carries the Span of its text in the mission
file) and raises `MissionError` with MC104 (syntax) or MC211 (unknown signal) diagnostics.
`check_formula(f, drones, regions, horizon) -> list[Diagnostic]` reports unknown names (MC201),
type errors (MC211) and intervals outside the horizon (MC208). `unparse(f) -> str` prints a
formula back in the same language (fully parenthesised where precedence needs it).

Grammar in `formula.lark` (LALR(1)). Precedence, loosest first: `implies` (right-assoc),
`or`, `and`, `until` (right-assoc), prefix `not` / `always[a,b]` / `eventually[a,b]`,
comparisons, `+ -`, `*`, unary minus. So `always[0,5] p and q` is `(always[0,5] p) and q` and
`p until[0,5] q and r` is `(p until[0,5] q) and r`.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Collection, Iterator
from importlib import resources

import lark

from missionc.diagnostics import Diagnostic, MissionError, did_you_mean
from missionc.ir.formula import (
    Always,
    And,
    Arith,
    ArithOp,
    BoolConst,
    CmpOp,
    Compare,
    Const,
    Eventually,
    Expr,
    Formula,
    Implies,
    InRegion,
    Not,
    Or,
    Signal,
    SignalKind,
    TimeInterval,
    Until,
)
from missionc.ir.span import Span
from missionc.syntax import limits

Locate = Callable[[int, int], Span]

_TERMINAL_TEXT = {
    "LPAR": "`(`",
    "RPAR": "`)`",
    "LSQB": "`[`",
    "RSQB": "`]`",
    "COMMA": "`,`",
    "CMP": "a comparison (`<`, `<=`, `>`, `>=`)",
    "ADD": "`+`",
    "SUB": "`-`",
    "MUL": "`*`",
    "NAME": "a name",
    "NUMBER": "a number",
    "HORIZON": "`T`",
    "TRUE": "`true`",
    "FALSE": "`false`",
    "NOT": "`not`",
    "AND": "`and`",
    "OR": "`or`",
    "IMPLIES": "`implies`",
    "UNTIL": "`until[a, b]`",
    "ALWAYS": "`always[a, b]`",
    "EVENTUALLY": "`eventually[a, b]`",
    "IN": "`in(drone, region)`",
    "$END": "the end of the formula",
}


@functools.cache
def _parser() -> lark.Lark:
    grammar = resources.files("missionc.syntax").joinpath("formula.lark").read_text("utf-8")
    return lark.Lark(grammar, parser="lalr", propagate_positions=True, maybe_placeholders=False)


def _describe(names: Collection[str]) -> str:
    texts = sorted({_TERMINAL_TEXT.get(n, f"`{n.lower()}`") for n in names})
    if not texts:
        return "nothing"
    if len(texts) == 1:
        return texts[0]
    return ", ".join(texts[:-1]) + " or " + texts[-1]


def _syntax_error(exc: lark.UnexpectedInput, text: str, locate: Locate) -> Diagnostic:
    pos = min(max(exc.pos_in_stream or 0, 0), len(text))
    if isinstance(exc, lark.UnexpectedToken) and exc.token.type == "$END":
        pos = len(text.rstrip())
        found = "end of formula"
        expected = set(exc.expected)
    elif isinstance(exc, lark.UnexpectedToken):
        found = f"`{exc.token}`"
        expected = set(exc.expected)
    elif isinstance(exc, lark.UnexpectedCharacters):
        found = f"character `{text[pos]}`" if pos < len(text) else "end of formula"
        expected = set(exc.allowed or ())
    else:  # UnexpectedEOF
        pos = len(text.rstrip())
        found = "end of formula"
        expected = set(getattr(exc, "expected", ()) or ())
    end = min(pos + 1, len(text)) if pos < len(text) else pos
    hint = None
    if isinstance(exc, lark.UnexpectedCharacters) and pos < len(text):
        hint = "formulas use names, numbers, ( ) [ ] , + - * < <= > >= and keywords"
    elif expected & {"RPAR", "RSQB"} and found == "end of formula":
        hint = "a parenthesis or bracket is not closed"
    elif "CMP" in expected:
        hint = "a signal must be compared with something, e.g. `z(d1) <= 13`"
    elif expected & {"NAME", "NUMBER", "LPAR"}:
        hint = "operators need operands, e.g. `always[0, T] z(d1) <= 13`"
    return Diagnostic(
        "MC104",
        f"formula syntax error: unexpected {found}; expected {_describe(expected)}",
        locate(pos, end),
        hint,
    )


_CHAINS = frozenset({"and_", "or_"})
"""Rules whose left-nested chains become one n-ary node (one level of nesting)."""


def _too_long(text: str, locate: Locate) -> Diagnostic | None:
    if len(text) <= limits.MAX_FORMULA_LENGTH:
        return None
    return Diagnostic(
        "MC108",
        f"the formula is {len(text):,} characters long, more than the "
        f"{limits.MAX_FORMULA_LENGTH:,} a requirement may have",
        locate(0, 1),
        "split it into several requirements (each is a clause of its own)",
    )


def _too_deep(tree: lark.Tree[lark.Token], locate: Locate) -> Diagnostic | None:
    """MC108 at the first node nested deeper than `limits.MAX_FORMULA_DEPTH` (a chain of
    one operator, `a and b and c`, is one level); an explicit stack, no recursion."""
    stack: list[tuple[lark.Tree[lark.Token], int]] = [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > limits.MAX_FORMULA_DEPTH:
            return Diagnostic(
                "MC108",
                f"the formula nests operators more than {limits.MAX_FORMULA_DEPTH} deep",
                locate(node.meta.start_pos, node.meta.end_pos),
                "write the requirement flatter, or as several requirements",
            )
        for child in node.children:
            if isinstance(child, lark.Tree):
                same_chain = child.data == node.data and node.data in _CHAINS
                stack.append((child, depth if same_chain else depth + 1))
    return None


def parse_formula(text: str, locate: Locate, horizon: float) -> Formula:
    """Parse one formula; interval bounds are evaluated (`T` = `horizon`), not checked.

    Raises MissionError (MC104 syntax error, MC108 a formula longer or deeper than `limits`
    allows, MC103 a number that is not finite or beyond `limits.MAX_FORMULA_CONSTANT`, MC211
    unknown signal name or non-constant bound).
    """
    long = _too_long(text, locate)
    if long is not None:
        raise MissionError([long])
    try:
        tree = _parser().parse(text)
    except lark.UnexpectedInput as exc:
        raise MissionError([_syntax_error(exc, text, locate)]) from None
    deep = _too_deep(tree, locate)
    if deep is not None:
        raise MissionError([deep])
    builder = _Builder(locate, horizon)
    formula = builder.formula(tree)
    if builder.errors:
        raise MissionError(builder.errors)
    return formula


class _Builder:
    """Walks the lark tree into the typed AST, collecting MC211 errors."""

    def __init__(self, locate: Locate, horizon: float) -> None:
        self.locate = locate
        self.horizon = horizon
        self.errors: list[Diagnostic] = []

    def span(self, node: lark.Tree[lark.Token] | lark.Token) -> Span:
        if isinstance(node, lark.Token):
            start = node.start_pos or 0
            return self.locate(start, node.end_pos or start + len(node))
        return self.locate(node.meta.start_pos, node.meta.end_pos)

    def formula(self, t: lark.Tree[lark.Token] | lark.Token) -> Formula:
        assert isinstance(t, lark.Tree)
        kids = [c for c in t.children if not (isinstance(c, lark.Token) and c.type == "CMP")]
        sp = self.span(t)
        rule = t.data
        if rule == "implies":
            return Implies(self.formula(t.children[0]), self.formula(t.children[1]), sp)
        if rule in _CHAINS:
            cls = And if rule == "and_" else Or
            # a left-nested chain of the same operator is one n-ary node; walked down its
            # left spine, not by recursion (a chain may be thousands long)
            rights: list[lark.Tree[lark.Token] | lark.Token] = []
            node: lark.Tree[lark.Token] | lark.Token = t
            while isinstance(node, lark.Tree) and node.data == rule:
                left, right = node.children
                rights.append(right)
                node = left
            parts = [self.formula(node), *(self.formula(r) for r in reversed(rights))]
            return cls(tuple(parts), sp)
        if rule == "not_":
            return Not(self.formula(t.children[0]), sp)
        if rule in ("always", "eventually"):
            op = Always if rule == "always" else Eventually
            return op(self.interval(t.children[0]), self.formula(t.children[1]), sp)
        if rule == "until":
            left, itv, right = t.children
            return Until(self.interval(itv), self.formula(left), self.formula(right), sp)
        if rule in ("true", "false"):
            return BoolConst(rule == "true", sp)
        if rule == "compare":
            tok = next(c for c in t.children if isinstance(c, lark.Token) and c.type == "CMP")
            return Compare(CmpOp(str(tok)), self.expr(kids[0]), self.expr(kids[1]), sp)
        if rule == "in_region":
            drone, region = t.children
            assert isinstance(drone, lark.Token) and isinstance(region, lark.Token)
            return InRegion(str(drone), str(region), sp, self.span(drone), self.span(region))
        raise AssertionError(f"unexpected formula rule {rule}")  # pragma: no cover

    def expr(self, t: lark.Tree[lark.Token] | lark.Token) -> Expr:
        assert isinstance(t, lark.Tree)
        sp = self.span(t)
        rule = t.data
        if rule == "number":
            return self.finite(Const(float(str(t.children[0])), sp))
        if rule == "horizon":
            return Const(float(self.horizon), sp)
        if rule == "neg":
            inner = self.expr(t.children[1])
            if isinstance(inner, Const):
                return Const(-inner.value, sp)
            return Arith(ArithOp.SUB, Const(0.0, sp), inner, sp)
        if rule == "arith":
            left, op, right = t.children
            e = Arith(ArithOp(str(op)), self.expr(left), self.expr(right), sp)
            a, b, value = const_value(e.left), const_value(e.right), const_value(e)
            if a is not None and b is not None and value is not None:
                within = abs(a) <= limits.MAX_FORMULA_CONSTANT >= abs(b)
                if within:  # report where a constant expression leaves the range, once
                    self.finite(Const(value, sp))
            return e
        if rule == "signal":
            name, *drones = t.children
            assert isinstance(name, lark.Token)
            try:
                kind = SignalKind(str(name))
            except ValueError:
                known = [k.value for k in SignalKind]
                hint = did_you_mean(str(name), known) or ("known signals: " + ", ".join(known))
                self.errors.append(
                    Diagnostic("MC211", f"unknown signal `{name}`", self.span(name), hint)
                )
                kind = SignalKind.X
            return Signal(kind, tuple(str(d) for d in drones), sp)
        raise AssertionError(f"unexpected expression rule {rule}")  # pragma: no cover

    def finite(self, c: Const) -> Const:
        """`c`, after an MC103 when its value is not finite or beyond the largest constant
        (`limits.MAX_FORMULA_CONSTANT`): such a number reaches the solvers as NaN or inf."""
        if not abs(c.value) <= limits.MAX_FORMULA_CONSTANT:
            self.errors.append(
                Diagnostic(
                    "MC103",
                    f"the number {c.value:g} is beyond the largest a formula may use "
                    f"(±{limits.MAX_FORMULA_CONSTANT:g})",
                    c.span,
                    "signals are metres, m/s and diverter counts: is a digit too many?",
                )
            )
            return Const(0.0, c.span)
        return c

    def interval(self, t: lark.Tree[lark.Token] | lark.Token) -> TimeInterval:
        assert isinstance(t, lark.Tree)
        lo, hi = (self.constant(c) for c in t.children)
        return TimeInterval(lo, hi, self.span(t))

    def constant(self, t: lark.Tree[lark.Token] | lark.Token) -> float:
        e = self.expr(t)
        value = const_value(e)
        if value is None:
            self.errors.append(
                Diagnostic(
                    "MC211",
                    "interval bounds must be numbers (they may use the horizon `T`)",
                    e.span,
                    "write e.g. `[0, T - 10]`",
                )
            )
            return 0.0
        return value


def const_value(e: Expr) -> float | None:
    """The value of a signal-free expression, or None when it reads a signal."""
    if isinstance(e, Const):
        return e.value
    if isinstance(e, Signal):
        return None
    a, b = const_value(e.left), const_value(e.right)
    if a is None or b is None:
        return None
    if e.op is ArithOp.ADD:
        return a + b
    if e.op is ArithOp.SUB:
        return a - b
    return a * b


# ---------------------------------------------------------------------------------- printer

_PREC = {Implies: 1, Or: 2, And: 3, Until: 4, Not: 5, Always: 5, Eventually: 5}


def _num(v: float) -> str:
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def unparse_expr(e: Expr, prec: int = 0) -> str:
    """Text of an arithmetic expression (parenthesised where precedence needs it)."""
    if isinstance(e, Const):
        s = _num(e.value)
        return f"({s})" if e.value < 0 and prec > 0 else s
    if isinstance(e, Signal):
        return f"{e.kind.value}({', '.join(e.drones)})"
    p = 2 if e.op is ArithOp.MUL else 1
    text = f"{unparse_expr(e.left, p)} {e.op.value} {unparse_expr(e.right, p + 1)}"
    return f"({text})" if p < prec else text


def _itv(i: TimeInterval) -> str:
    return f"[{_num(i.lo)}, {_num(i.hi)}]"


def unparse(f: Formula, prec: int = 0) -> str:
    """Text of a formula in the mission language; parsing it gives back the same AST shape."""
    if isinstance(f, BoolConst):
        return "true" if f.value else "false"
    if isinstance(f, Compare):
        return f"{unparse_expr(f.left)} {f.op.value} {unparse_expr(f.right)}"
    if isinstance(f, InRegion):
        return f"in({f.drone}, {f.region})"
    p = _PREC[type(f)]
    if isinstance(f, Implies):
        text = f"{unparse(f.left, p + 1)} implies {unparse(f.right, p)}"
    elif isinstance(f, And | Or):
        word = " and " if isinstance(f, And) else " or "
        text = word.join(unparse(c, p + 1) for c in f.children)
    elif isinstance(f, Until):
        text = f"{unparse(f.left, p + 1)} until{_itv(f.interval)} {unparse(f.right, p)}"
    elif isinstance(f, Not):
        text = f"not {unparse(f.child, p)}"
    else:
        word = "always" if isinstance(f, Always) else "eventually"
        text = f"{word}{_itv(f.interval)} {unparse(f.child, p)}"
    return f"({text})" if p < prec else text


# ---------------------------------------------------------------------------------- checker


def _signals(e: Expr) -> Iterator[Signal]:
    if isinstance(e, Signal):
        yield e
    elif isinstance(e, Arith):
        yield from _signals(e.left)
        yield from _signals(e.right)


def children(f: Formula) -> tuple[Formula, ...]:
    """Direct sub-formulas of a formula node."""
    if isinstance(f, And | Or):
        return f.children
    if isinstance(f, Not | Always | Eventually):
        return (f.child,)
    if isinstance(f, Implies | Until):
        return (f.left, f.right)
    return ()


def check_formula(
    f: Formula, drones: Collection[str], regions: Collection[str], horizon: float
) -> list[Diagnostic]:
    """Diagnostics of one parsed formula: MC201 unknown drone/region, MC211 type errors,
    MC208 an interval with lo < 0 or lo > hi, or that reaches past the horizon when the
    formula is evaluated at t = 0 (nested intervals add up)."""
    checker = _FormulaChecker(drones, regions, horizon)
    checker.walk(f, 0.0)
    return checker.out


class _FormulaChecker:
    """`check_formula`'s walk: the names it knows and the diagnostics found so far."""

    def __init__(self, drones: Collection[str], regions: Collection[str], horizon: float):
        self.drones, self.regions, self.horizon = drones, regions, horizon
        self.drone_set, self.region_set = set(drones), set(regions)
        self.out: list[Diagnostic] = []

    def drone_name(self, name: str, span: Span) -> None:
        if name not in self.drone_set:
            self.out.append(
                Diagnostic(
                    "MC201", f"unknown drone `{name}`", span, did_you_mean(name, self.drones)
                )
            )

    def check_expr(self, e: Expr) -> None:
        for s in _signals(e):
            if len(s.drones) != s.kind.arity:
                want = "one drone" if s.kind.arity == 1 else "two drones"
                self.out.append(
                    Diagnostic(
                        "MC211",
                        f"`{s.kind.value}` takes {want}, got {len(s.drones)}",
                        s.span,
                        "write e.g. `dist(d1, d2)`" if s.kind.arity == 2 else "e.g. `z(d1)`",
                    )
                )
                continue
            for d in s.drones:
                self.drone_name(d, s.span)
            if s.kind is SignalKind.DIST and s.drones[0] == s.drones[1]:
                self.out.append(
                    Diagnostic(
                        "MC211",
                        f"`dist({s.drones[0]}, {s.drones[1]})` is the distance of a drone "
                        "to itself (always 0)",
                        s.span,
                        "name two different drones",
                    )
                )

    def check_compare(self, c: Compare) -> None:
        self.check_expr(c.left)
        self.check_expr(c.right)
        sigs = [*_signals(c.left), *_signals(c.right)]
        payload = [s for s in sigs if s.kind is SignalKind.PAYLOAD]
        if payload and (len(payload) != 1 or len(sigs) != 1 or not _affine_one(c)):
            self.out.append(
                Diagnostic(
                    "MC211",
                    "`payload` is a count of diverters: compare one payload with a number",
                    c.span,
                    "write e.g. `payload(d1) >= 1`",
                )
            )

    def check_region(self, g: InRegion) -> None:
        self.drone_name(g.drone, g.drone_span)
        if g.region not in self.region_set:
            self.out.append(
                Diagnostic(
                    "MC201",
                    f"unknown region `{g.region}`",
                    g.region_span,
                    did_you_mean(g.region, self.regions),
                )
            )

    def interval_end(self, itv: TimeInterval, offset: float) -> float | None:
        """Where the interval reads the signal until, or None (MC208) when it is empty,
        starts before 0 or reaches past the horizon."""
        if itv.lo < 0 or itv.lo > itv.hi:
            self.out.append(
                Diagnostic(
                    "MC208",
                    f"interval [{_num(itv.lo)}, {_num(itv.hi)}] is empty or starts before 0",
                    itv.span,
                    "write [a, b] with 0 <= a <= b",
                )
            )
            return None
        end = offset + itv.hi
        if end > self.horizon + 1e-9:
            nested = f" (nested at +{_num(offset)} s)" if offset > 0 else ""
            self.out.append(
                Diagnostic(
                    "MC208",
                    f"interval [{_num(itv.lo)}, {_num(itv.hi)}]{nested} reads the signal "
                    f"until t = {_num(end)} s, after the horizon T = {_num(self.horizon)} s",
                    itv.span,
                    "shorten the interval, e.g. `[0, T - 10]` inside a 10 s operator",
                )
            )
            return None
        return end

    def walk(self, g: Formula, offset: float) -> None:
        if isinstance(g, Compare):
            self.check_compare(g)
            return
        if isinstance(g, InRegion):
            self.check_region(g)
            return
        if isinstance(g, Always | Eventually | Until):
            end = self.interval_end(g.interval, offset)
            if end is None:
                return
            for c in children(g):
                self.walk(c, end)
            return
        for c in children(g):
            self.walk(c, offset)


def _affine_one(c: Compare) -> bool:
    """True when the comparison is `payload(d) op number` up to constant folding."""
    for side, other in ((c.left, c.right), (c.right, c.left)):
        if isinstance(side, Signal) and const_value(other) is not None:
            return True
    return False


__all__ = [
    "check_formula",
    "children",
    "const_value",
    "parse_formula",
    "unparse",
    "unparse_expr",
]
