"""The build output folder: written atomically, compared for `--check`.

Input: artefact bytes by relative path. Output: `DIR/<mission>/` holding exactly those files,
replaced in one rename (a failed build leaves the previous folder untouched), or the list of
differences between the files on disk and a fresh build.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

UNSTABLE = frozenset({"build_results.json"})
"""Files allowed to differ between identical builds (timings, host, versions)."""


def write_atomically(target: Path, files: dict[str, bytes]) -> None:
    """Replace folder `target` by one holding exactly `files`."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        for rel, data in sorted(files.items()):
            path = tmp / rel
            if Path(rel).is_absolute() or ".." in Path(rel).parts:
                raise ValueError(f"artefact path escapes the output folder: {rel}")
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        old = None
        if target.exists():
            old = target.with_name(f".{target.name}.old.{os.getpid()}")
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _crew_replans(target: Path, files: dict[str, bytes]) -> set[str]:
    """Folders `replan/<event>/` on disk that the build does not make: replans written by
    `missionc replan` after it (their manifest has a `replan` section)."""
    out: set[str] = set()
    root = target / "replan"
    if not root.is_dir():
        return out
    for sub in sorted(root.iterdir()):
        rel = f"replan/{sub.name}"
        if f"{rel}/manifest.json" in files or not (sub / "manifest.json").is_file():
            continue
        try:
            doc = json.loads((sub / "manifest.json").read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(doc, dict) and "replan" in doc:
            out.add(rel + "/")
    return out


def differences(target: Path, files: dict[str, bytes]) -> list[str]:
    """Relative paths that are missing, extra or changed on disk (unstable files ignored).
    The replans `missionc replan` wrote into the folder after the build are not the build's
    files: they are not counted as extra."""
    target = Path(target)
    on_disk = (
        {str(p.relative_to(target)) for p in target.rglob("*") if p.is_file()}
        if target.is_dir()
        else set()
    )
    crew = _crew_replans(target, files)
    on_disk = {rel for rel in on_disk if not any(rel.startswith(c) for c in crew)}
    out = []
    for rel in sorted(set(files) | on_disk):
        if rel in UNSTABLE:
            continue
        if rel not in on_disk:
            out.append(f"missing  {rel}")
        elif rel not in files:
            out.append(f"extra    {rel}")
        elif (target / rel).read_bytes() != files[rel]:
            out.append(f"changed  {rel}")
    return out
