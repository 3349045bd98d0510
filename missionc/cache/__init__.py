"""The build cache: results of pure computations stored under the sha256 of what they read.

`fingerprint.digest(*values)` is the key: the sha256 of the exact, typed bytes of its values
(floats bit for bit, arrays with dtype and shape, dataclasses with their class and fields),
ignoring source spans, which no cached result carries. `version.code_version()` names the
code and the numerical libraries a result came from, so a new missionc or solver never reads
an older entry. `store.Cache` is the folder of entries; each entry carries the sha256 of its
payload and is dropped, never used, when it does not match.
"""

from __future__ import annotations

from missionc.cache.fingerprint import digest
from missionc.cache.store import DEFAULT_FOLDER, Cache, CacheStats, memo
from missionc.cache.version import code_version

__all__ = ["DEFAULT_FOLDER", "Cache", "CacheStats", "code_version", "digest", "memo"]
