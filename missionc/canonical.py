"""Canonical text for every artefact: sorted keys, fixed float format, no NaN.

Input: JSON-like values (dict, list, tuple, str, int, float, bool, None) or floats.
Output: bytes (JSON) or str (one number) that depend only on the values, never on dict order,
platform or Python version. Floats are written with a fixed number of decimals, trailing
zeros stripped (`1.5`, `2.0`, `-0.125`); minus zero is written as `0.0`. A `Decimal` is
written exactly as it is (coordinates in 1e-7 degree).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from decimal import Decimal
from functools import cache

DEFAULT_DIGITS = 6
"""Decimals of a float in canonical JSON: micrometres, microseconds, micro-units."""


def fmt_float(x: float, digits: int = DEFAULT_DIGITS) -> str:
    """A finite float with at most `digits` decimals, trailing zeros removed, one kept."""
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"cannot write a non-finite number canonically: {v!r}")
    text = f"{v:.{digits}f}"
    if "." in text:
        text = text.rstrip("0")
        if text.endswith("."):
            text += "0"
    if text.lstrip("-").strip("0.") == "":
        return "0.0"
    return text


def fmt_fixed(x: float, digits: int) -> str:
    """A finite float with exactly `digits` decimals (for column formats such as CSV)."""
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"cannot write a non-finite number canonically: {v!r}")
    text = f"{v:.{digits}f}"
    if text.startswith("-") and text.lstrip("-").strip("0.") == "":
        text = text[1:]
    return text


@cache
def _key(key: str) -> str:
    return json.dumps(key, ensure_ascii=False)


def _encode(value: object, digits: int, out: list[str], indent: int | None, level: int) -> None:
    if value is None:
        out.append("null")
    elif value is True:
        out.append("true")
    elif value is False:
        out.append("false")
    elif isinstance(value, int):
        out.append(str(int(value)))
    elif isinstance(value, Decimal):  # an exact decimal, written as it is
        out.append(format(value, "f"))
    elif isinstance(value, float):
        out.append(fmt_float(value, digits))
    elif isinstance(value, str):
        out.append(json.dumps(value, ensure_ascii=False))
    elif isinstance(value, Mapping):
        keys = list(value.keys())
        if any(not isinstance(k, str) for k in keys):
            raise TypeError("canonical JSON objects need string keys")
        if not keys:
            out.append("{}")
            return
        out.append("{")
        for i, key in enumerate(sorted(keys)):
            if i:
                out.append(",")
            _newline(out, indent, level + 1)
            out.append(_key(key))
            out.append(": " if indent is not None else ":")
            _encode(value[key], digits, out, indent, level + 1)
        _newline(out, indent, level)
        out.append("}")
    elif isinstance(value, Sequence):
        if not value:
            out.append("[]")
            return
        out.append("[")
        for i, item in enumerate(value):
            if i:
                out.append(",")
            _newline(out, indent, level + 1)
            _encode(item, digits, out, indent, level + 1)
        _newline(out, indent, level)
        out.append("]")
    elif hasattr(value, "__index__"):  # numpy integers
        out.append(str(value.__index__()))
    elif hasattr(value, "__float__"):  # numpy floats
        out.append(fmt_float(float(value), digits))  # type: ignore[arg-type]
    else:
        raise TypeError(f"cannot write {type(value).__name__} as canonical JSON")


def _newline(out: list[str], indent: int | None, level: int) -> None:
    if indent is not None:
        out.append("\n" + " " * (indent * level))


def canonical_json(
    value: object, *, digits: int = DEFAULT_DIGITS, indent: int | None = None
) -> bytes:
    """UTF-8 canonical JSON of `value`: compact (or indented), sorted keys, fixed floats.

    An indented document ends with a newline; a compact one (an MCAP message) does not."""
    out: list[str] = []
    _encode(value, digits, out, indent, 0)
    if indent is not None:
        out.append("\n")
    return "".join(out).encode("utf-8")


def fmt_e7(value_e7: int) -> str:
    """An integer of 1e-7 degree as exact decimal degrees with seven decimals."""
    sign = "-" if value_e7 < 0 else ""
    whole, frac = divmod(abs(int(value_e7)), 10_000_000)
    return f"{sign}{whole}.{frac:07d}"


def e7_decimal(value_e7: int) -> Decimal:
    """An integer of 1e-7 degree as an exact `Decimal` for canonical JSON."""
    return Decimal(fmt_e7(value_e7))
