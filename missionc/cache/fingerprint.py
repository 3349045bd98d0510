"""Cache keys: the sha256 of the exact, typed bytes of a value.

Input: values made of None, bools, ints, floats, strings, bytes, enums, numpy arrays and
scalars, tuples, lists, mappings, sets and dataclasses. Output: a hex sha256 that changes
whenever any number changes in any bit (floats are hashed as `float.hex`, arrays as their
raw bytes with dtype and shape) and never depends on dict order. `Span` values (where a node
came from in the mission file) hash as one constant: they only place diagnostics, and
diagnostics are never cached. Any other type is a TypeError, so nothing is keyed by accident.
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np

from missionc.ir.span import Span


class _Sink(Protocol):
    def update(self, data: bytes, /) -> None: ...


def _tag(h: _Sink, tag: bytes, body: bytes) -> None:
    h.update(tag + len(body).to_bytes(8, "little") + body)


def feed(h: _Sink, value: Any) -> None:
    """Write the typed bytes of `value` into the hash `h` (see the module docstring)."""
    if value is None:
        h.update(b"N")
    elif isinstance(value, bool | np.bool_):
        h.update(b"T" if value else b"F")
    elif isinstance(value, Span):
        h.update(b"S")
    elif isinstance(value, enum.Enum):
        _tag(h, b"E", f"{type(value).__module__}.{type(value).__qualname__}".encode())
        feed(h, value.value)
    elif isinstance(value, int | np.integer):
        _tag(h, b"i", str(int(value)).encode())
    elif isinstance(value, float | np.floating):
        _tag(h, b"f", float(value).hex().encode())
    elif isinstance(value, str):
        _tag(h, b"s", value.encode("utf-8"))
    elif isinstance(value, bytes):
        _tag(h, b"b", value)
    elif isinstance(value, np.ndarray):
        _array(h, value)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        _tag(h, b"D", f"{type(value).__module__}.{type(value).__qualname__}".encode())
        for f in dataclasses.fields(value):
            _tag(h, b"k", f.name.encode())
            feed(h, getattr(value, f.name))
    elif isinstance(value, Mapping):
        items = sorted((digest(k), k, v) for k, v in value.items())
        _tag(h, b"M", str(len(items)).encode())
        for _, k, v in items:
            feed(h, k)
            feed(h, v)
    elif isinstance(value, tuple | list):
        _tag(h, b"L" if isinstance(value, list) else b"U", str(len(value)).encode())
        for item in value:
            feed(h, item)
    elif isinstance(value, frozenset | set):
        keys = sorted(digest(item) for item in value)
        _tag(h, b"Z", "".join(keys).encode())
    else:
        raise TypeError(f"cannot key a cache entry on {type(value).__name__}")


def _array(h: _Sink, a: np.ndarray[Any, Any]) -> None:
    if a.dtype.hasobject:
        raise TypeError("cannot key a cache entry on an object array")
    c = np.ascontiguousarray(a)
    _tag(h, b"A", f"{c.dtype.str}{c.shape}".encode())
    _tag(h, b"a", c.tobytes())


def digest(*values: Any) -> str:
    """The hex sha256 of the typed bytes of `values`."""
    h = hashlib.sha256()
    feed(h, values)
    return h.hexdigest()
