"""Dumping any IR to plain data for canonical JSON (`--emit-ir`).

Input: a frozen dataclass tree (enums, tuples, spans). Output: dicts, lists, strings and
numbers; enums become their value, spans `file:line:col`, dataclasses a dict of fields.
"""

from __future__ import annotations

import dataclasses
import enum
from typing import Any

from missionc.canonical import canonical_json
from missionc.ir.span import Span


def to_data(obj: Any) -> Any:
    if isinstance(obj, Span):
        return str(obj)
    if isinstance(obj, enum.Enum):
        return obj.value
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_data(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple | list):
        return [to_data(x) for x in obj]
    if isinstance(obj, dict):
        return {str(k): to_data(v) for k, v in obj.items()}
    if isinstance(obj, bool | int | float | str) or obj is None:
        return obj
    raise TypeError(f"cannot dump {type(obj).__name__}")


def dump_ir(obj: Any) -> bytes:
    """Canonical JSON bytes of an IR object."""
    return canonical_json(to_data(obj), indent=2)
