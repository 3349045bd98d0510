"""The cache's keys and folder: exact typed fingerprints, entries checked by their sha256."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from missionc.cache import Cache, code_version, digest, memo
from missionc.ir.mission import Box, Obstacle, ObstacleKind
from missionc.ir.span import Span


def test_a_float_changed_in_its_last_bit_changes_the_key() -> None:
    x = 0.1
    assert digest(x) != digest(np.nextafter(x, 1.0))
    assert digest(np.array([x, 2.0])) != digest(np.array([np.nextafter(x, 1.0), 2.0]))


def test_types_and_shapes_are_part_of_the_key() -> None:
    assert digest(1) != digest(1.0) != digest("1")
    assert digest((1, 2)) != digest([1, 2])
    a = np.arange(6, dtype=np.float64)
    assert digest(a) != digest(a.reshape(2, 3)) != digest(a.astype(np.float32))
    assert digest(("ab", "c")) != digest(("a", "bc"))


def test_dict_order_does_not_change_the_key() -> None:
    assert digest({"a": 1, "b": 2}) == digest({"b": 2, "a": 1})
    assert digest({"a": 1}) != digest({"a": 2})


def test_spans_do_not_change_the_key_but_every_other_field_does() -> None:
    box = Box((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    a = Obstacle("o", box, ObstacleKind.BOX, Span("a.yaml", 3, 4))
    assert digest(a) == digest(dataclasses.replace(a, span=Span("b.yaml", 9, 1)))
    assert digest(a) != digest(dataclasses.replace(a, kind=ObstacleKind.TOWER))
    assert digest(a) != digest(dataclasses.replace(a, box=Box((0.0, 0.0, 0.0), (1.0, 1.0, 2.0))))


def test_an_unknown_type_is_refused() -> None:
    with pytest.raises(TypeError):
        digest(object())
    with pytest.raises(TypeError):
        digest(np.array([object()]))


def test_the_code_version_is_stable_within_a_process() -> None:
    assert code_version() == code_version()
    assert len(code_version()) == 64


def test_an_entry_reads_back_and_a_damaged_one_is_dropped(tmp_path: Path) -> None:
    cache = Cache(tmp_path)
    key = digest("k")
    cache.put("stage", key, b"payload")
    assert cache.get("stage", key) == b"payload"
    (entry,) = tmp_path.rglob("*.entry")
    raw = bytearray(entry.read_bytes())
    raw[-1] ^= 0x01
    entry.write_bytes(bytes(raw))
    assert cache.get("stage", key) is None
    assert not entry.exists()
    assert cache.stats.to_json() == {
        "hits": {"stage": 1},
        "misses": {"stage": 1},
        "corrupt": {"stage": 1},
    }


def test_an_entry_moved_under_another_key_is_refused(tmp_path: Path) -> None:
    cache = Cache(tmp_path)
    a, b = digest("a"), digest("b")
    cache.put("stage", a, b"for a")
    (entry,) = tmp_path.rglob("*.entry")
    target = tmp_path / "stage" / b[:2] / f"{b}.entry"
    target.parent.mkdir(parents=True, exist_ok=True)
    entry.rename(target)
    assert cache.get("stage", b) is None
    assert cache.stats.corrupt == {"stage": 1}


def test_an_unwritable_cache_never_fails(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_bytes(b"")
    cache = Cache(blocker / "below")  # a folder below a file cannot be made
    assert memo(cache, "stage", (1,), lambda: 42, lambda v: str(v).encode(), int) == 42
    assert cache.get("stage", digest("x")) is None


def test_memo_computes_once_and_recomputes_what_does_not_decode(tmp_path: Path) -> None:
    cache = Cache(tmp_path)
    calls: list[int] = []

    def compute() -> int:
        calls.append(1)
        return 7

    def encode(v: int) -> bytes:
        return str(v).encode()

    assert memo(cache, "stage", ("x",), compute, encode, int) == 7
    assert memo(cache, "stage", ("x",), compute, encode, int) == 7
    assert len(calls) == 1
    assert memo(cache, "stage", ("y",), compute, encode, int) == 7
    assert len(calls) == 2

    def refuse(_b: bytes) -> int:
        raise ValueError("not a payload")

    assert memo(cache, "stage", ("x",), compute, encode, refuse) == 7
    assert len(calls) == 3
    assert cache.stats.corrupt == {"stage": 1}
