"""The cache folder: entries stored under their key, each checked by the sha256 of its payload.

Input: a folder (created on first write), a namespace (the stage, e.g. `assign`) and a key
(`fingerprint.digest` of the stage's version and of everything it reads). Output: the payload
bytes of an entry, or None when there is none or when it does not check out: an entry whose
header names another key or whose payload does not hash to the sha256 in its header (a torn
write, a disk error, an edit by hand) is counted as corrupt, deleted and computed again.

Entries are written to a temporary file and renamed into place, so readers in other processes
(the workers of a cluster sharing the folder) see a whole entry or none; two writers of one
key write the same bytes. A cache that cannot be read or written (a read-only checkout, a full
disk) never fails a build: the entry is computed and the build goes on without it. Payloads
are data (JSON, numpy arrays read without pickle), never code.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

MAGIC = b"missionc-cache 1\n"
DEFAULT_FOLDER = ".missionc-cache"
"""The cache folder's name beside the output folders (`DIR/.missionc-cache/`)."""


@dataclass
class CacheStats:
    """Lookups of one build, per namespace: hits, misses, corrupt entries dropped."""

    hits: dict[str, int] = field(default_factory=dict)
    misses: dict[str, int] = field(default_factory=dict)
    corrupt: dict[str, int] = field(default_factory=dict)

    def count(self, table: dict[str, int], namespace: str) -> None:
        table[namespace] = table.get(namespace, 0) + 1

    def to_json(self) -> dict[str, dict[str, int]]:
        return {
            "hits": dict(sorted(self.hits.items())),
            "misses": dict(sorted(self.misses.items())),
            "corrupt": dict(sorted(self.corrupt.items())),
        }


class Cache:
    """A folder of cache entries (see the module docstring)."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.stats = CacheStats()

    def _path(self, namespace: str, key: str) -> Path:
        if not namespace.isidentifier() or not all(c in "0123456789abcdef" for c in key):
            raise ValueError(f"bad cache address {namespace}/{key}")
        return self.root / namespace / key[:2] / f"{key}.entry"

    def get(self, namespace: str, key: str) -> bytes | None:
        """The payload stored under `key`, or None (absent, unreadable or corrupt)."""
        path = self._path(namespace, key)
        try:
            raw = path.read_bytes()
        except OSError:
            self.stats.count(self.stats.misses, namespace)
            return None
        payload = _payload(raw, namespace, key)
        if payload is None:
            self.stats.count(self.stats.corrupt, namespace)
            self.stats.count(self.stats.misses, namespace)
            try:
                path.unlink()
            except OSError:
                pass
            return None
        self.stats.count(self.stats.hits, namespace)
        return payload

    def refuse(self, namespace: str) -> None:
        """Count the last hit in `namespace` as a corrupt entry (its payload did not decode)."""
        self.stats.hits[namespace] = self.stats.hits.get(namespace, 1) - 1
        self.stats.count(self.stats.corrupt, namespace)
        self.stats.count(self.stats.misses, namespace)

    def put(self, namespace: str, key: str, payload: bytes) -> None:
        """Store `payload` under `key` (atomically; errors are ignored, see the docstring)."""
        path = self._path(namespace, key)
        header = {
            "namespace": namespace,
            "key": key,
            "sha256": hashlib.sha256(payload).hexdigest(),
            "size": len(payload),
        }
        data = MAGIC + json.dumps(header, sort_keys=True).encode() + b"\n" + payload
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=".tmp.", dir=path.parent)
            try:
                with os.fdopen(fd, "wb") as f:
                    f.write(data)
                os.replace(tmp, path)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
        except OSError:
            pass


def _payload(raw: bytes, namespace: str, key: str) -> bytes | None:
    """The payload of an entry's bytes when its header and sha256 check out, else None."""
    if not raw.startswith(MAGIC):
        return None
    end = raw.find(b"\n", len(MAGIC))
    if end < 0:
        return None
    try:
        header = json.loads(raw[len(MAGIC) : end])
    except (ValueError, UnicodeDecodeError):
        return None
    payload = raw[end + 1 :]
    ok = (
        isinstance(header, dict)
        and header.get("namespace") == namespace
        and header.get("key") == key
        and header.get("size") == len(payload)
        and header.get("sha256") == hashlib.sha256(payload).hexdigest()
    )
    return payload if ok else None


def memo(
    cache: Cache | None,
    namespace: str,
    parts: tuple[object, ...],
    compute: Callable[[], T],
    encode: Callable[[T], bytes],
    decode: Callable[[bytes], T],
) -> T:
    """`compute()`, or the value stored under the key of `namespace`, the code version and
    `parts` (everything `compute` reads). A payload `decode` refuses (any exception) is a
    miss, counted as corrupt."""
    if cache is None:
        return compute()
    from missionc.cache.fingerprint import digest
    from missionc.cache.version import code_version

    key = digest(namespace, code_version(), parts)
    payload = cache.get(namespace, key)
    if payload is not None:
        try:
            return decode(payload)
        except Exception:  # a payload that does not decode is computed again
            cache.refuse(namespace)
    value = compute()
    cache.put(namespace, key, encode(value))
    return value
