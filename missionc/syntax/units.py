"""Quantities with units.

Rule: a plain number is SI (m, s, m/s, m/s²); a string `"<number> <unit>"` may name another
unit of the same dimension (`"2 min"`, `"15 ft"`, `"10 km/h"`). Input: a YAML value and the
dimension the field expects. Output: the value in SI, or a ValueError whose text is the hint.
"""

from __future__ import annotations

import enum
import math
import re


class Dim(enum.Enum):
    LENGTH = "length"
    TIME = "time"
    SPEED = "speed"
    ACCEL = "acceleration"
    NUMBER = "number"


UNITS: dict[Dim, dict[str, float]] = {
    Dim.LENGTH: {"m": 1.0, "km": 1000.0, "cm": 0.01, "mm": 0.001, "ft": 0.3048},
    Dim.TIME: {"s": 1.0, "ms": 0.001, "min": 60.0, "h": 3600.0},
    Dim.SPEED: {"m/s": 1.0, "km/h": 1 / 3.6, "kn": 1852 / 3600},
    Dim.ACCEL: {"m/s^2": 1.0, "m/s²": 1.0, "m/s2": 1.0, "g": 9.80665},
    Dim.NUMBER: {"": 1.0},
}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([^\s\d].*?)?\s*$")


def to_si(value: object, dim: Dim) -> float:
    """Convert a number or a `"<number> <unit>"` string of dimension `dim` to SI."""
    if isinstance(value, bool):
        raise ValueError(f"expected a {dim.value}, got a boolean")
    if isinstance(value, int | float):
        result = float(value)
    elif isinstance(value, str):
        m = _QUANTITY.match(value)
        if not m:
            raise ValueError(f"expected a {dim.value} such as {example(dim)}, got {value!r}")
        number, unit = float(m.group(1)), (m.group(2) or "")
        table = UNITS[dim]
        if unit == "":
            return to_si(number, dim)
        if unit not in table:
            known = ", ".join(u for u in table if u) or "none"
            raise ValueError(f"unit `{unit}` is not a {dim.value} unit (known: {known})")
        result = number * table[unit]
    else:
        raise ValueError(
            f"expected a {dim.value} such as {example(dim)}, got {type(value).__name__}"
        )
    if not math.isfinite(result):
        raise ValueError(f"expected a finite {dim.value}, got {value!r}")
    return result


def example(dim: Dim) -> str:
    return {
        Dim.LENGTH: '`10` or `"10 m"`',
        Dim.TIME: '`120` or `"2 min"`',
        Dim.SPEED: '`2` or `"2 m/s"`',
        Dim.ACCEL: '`1` or `"1 m/s^2"`',
        Dim.NUMBER: "`3`",
    }[dim]
