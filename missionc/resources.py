"""Where the package's data files are: the JSON Schemas of `schemas/`.

`missionc/schemas` is a link to the repository's top-level `schemas/` folder, so an editable
install reads the files in place and a wheel carries a copy inside the package (package data).
"""

from __future__ import annotations

from pathlib import Path

SCHEMA_DIR = Path(__file__).parent / "schemas"
"""The folder of the JSON Schemas (mission, manifest, state, MCAP messages)."""
