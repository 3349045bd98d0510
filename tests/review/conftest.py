"""Builds shared by the review tests (see `review_cases`): built once per session."""

from __future__ import annotations

from pathlib import Path

import pytest
from review_cases import BASE, EDITS, edited

from missionc import api


@pytest.fixture(scope="session")
def pair_builds(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """name → build folder: `base`, `rebuild` (the same file again) and one per edit."""
    tmp = tmp_path_factory.mktemp("pairs")
    sources = {"base": BASE, "rebuild": BASE}
    sources.update({name: edited(tmp, name) for name in EDITS})
    out: dict[str, Path] = {}
    for name, src in sources.items():
        out[name] = api.build(src, tmp / "out" / name).folder
    return out
