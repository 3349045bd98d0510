"""Typed AST of the STL expression language used for extra requirements.

Produced by `missionc.syntax.formula_parser.parse_formula`; names (drones, regions) are plain
strings resolved by the checker. Time bounds are seconds, already evaluated (`T` is the horizon).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from missionc.ir.span import Span


class CmpOp(enum.Enum):
    LT = "<"
    LE = "<="
    GT = ">"
    GE = ">="


class ArithOp(enum.Enum):
    ADD = "+"
    SUB = "-"
    MUL = "*"


class SignalKind(enum.Enum):
    """Signals of one drone (x, y, z, vx, vy, vz, speed, payload) or of two (dist)."""

    X = "x"
    Y = "y"
    Z = "z"
    VX = "vx"
    VY = "vy"
    VZ = "vz"
    SPEED = "speed"
    PAYLOAD = "payload"
    DIST = "dist"

    @property
    def arity(self) -> int:
        return 2 if self is SignalKind.DIST else 1


@dataclass(frozen=True, slots=True)
class Signal:
    kind: SignalKind
    drones: tuple[str, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Const:
    value: float
    span: Span


@dataclass(frozen=True, slots=True)
class Arith:
    op: ArithOp
    left: Expr
    right: Expr
    span: Span


Expr = Signal | Const | Arith


@dataclass(frozen=True, slots=True)
class Compare:
    op: CmpOp
    left: Expr
    right: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class InRegion:
    """`in(d1, rs1)`: drone d1 is inside the named box (station, home, target, obstacle)."""

    drone: str
    region: str
    span: Span
    drone_span: Span
    region_span: Span


@dataclass(frozen=True, slots=True)
class BoolConst:
    value: bool
    span: Span


@dataclass(frozen=True, slots=True)
class Not:
    child: Formula
    span: Span


@dataclass(frozen=True, slots=True)
class And:
    children: tuple[Formula, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Or:
    children: tuple[Formula, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Implies:
    left: Formula
    right: Formula
    span: Span


@dataclass(frozen=True, slots=True)
class TimeInterval:
    """[lo, hi] in seconds from the time the enclosing operator is evaluated."""

    lo: float
    hi: float
    span: Span


@dataclass(frozen=True, slots=True)
class Always:
    interval: TimeInterval
    child: Formula
    span: Span


@dataclass(frozen=True, slots=True)
class Eventually:
    interval: TimeInterval
    child: Formula
    span: Span


@dataclass(frozen=True, slots=True)
class Until:
    interval: TimeInterval
    left: Formula
    right: Formula
    span: Span


Formula = Compare | InRegion | BoolConst | Not | And | Or | Implies | Always | Eventually | Until
