"""The version part of every cache key: the code and the numerical libraries.

Input: none. Output: a hex sha256 over every source file of the installed `missionc`
package (its `.py` and `.lark` files, by relative path), the versions of the libraries whose
numbers a result depends on, and the Python version and processor, so that an entry is read
only by the very code (and arithmetic) that wrote it.
"""

from __future__ import annotations

import hashlib
import platform
import sys
from functools import cache
from importlib import metadata
from pathlib import Path

LIBRARIES = ("casadi", "highspy", "numpy", "pyomo", "pyvrp", "scipy")
"""Libraries whose arithmetic a stage's result depends on."""


def _library_versions() -> str:
    out = []
    for dist in LIBRARIES:
        try:
            out.append(f"{dist}={metadata.version(dist)}")
        except metadata.PackageNotFoundError:
            out.append(f"{dist}=absent")
    return ";".join(out)


def source_digest(root: Path) -> str:
    """The hex sha256 of the `.py` and `.lark` files below `root`, by relative path: the
    package's version, its firmware profiles, every stage's code."""
    h = hashlib.sha256()
    for path in sorted(p for p in root.rglob("*") if p.suffix in (".py", ".lark")):
        rel = path.relative_to(root).as_posix().encode()
        body = path.read_bytes()
        h.update(len(rel).to_bytes(4, "little") + rel + len(body).to_bytes(8, "little") + body)
    return h.hexdigest()


@cache
def code_version() -> str:
    """The hex sha256 naming this missionc's code and arithmetic (see the module docstring)."""
    env = f"{_library_versions()};python={sys.version};machine={platform.machine()}"
    h = hashlib.sha256(source_digest(Path(__file__).resolve().parents[1]).encode())
    h.update(env.encode())
    return h.hexdigest()
