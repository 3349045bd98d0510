"""What every picture shares: drone colours, the old/new look, and deterministic SVG.

Figures are made with `matplotlib.figure.Figure` (no pyplot, no global backend) under a
local `rc_context`, and written as SVG with a fixed hash salt, text kept as text and no
date, so the same build gives the same bytes.
"""

from __future__ import annotations

import io
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, cast

RC: dict[str, Any] = {
    "svg.hashsalt": "missionc",
    "svg.fonttype": "none",
    "svg.image_inline": True,
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "path.simplify": True,
    "path.simplify_threshold": 0.2,
    "axes.grid": True,
    "grid.color": "#dddddd",
    "grid.linewidth": 0.5,
}

PALETTE = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#bcbd22",
    "#7f7f7f",
)
UNASSIGNED = "#999999"
STATION = "#4a6fd6"
WIRE = "#222222"
TOWER = "#555560"
KEEP_CLEAR = "#f0a050"
EVENT = "#c00000"


@dataclass(frozen=True, slots=True)
class Look:
    """How one build is drawn: `new` solid and labelled, `old` dashed and faded."""

    role: str = "new"

    @property
    def linestyle(self) -> str:
        return "-" if self.role == "new" else (0, (4, 2))  # type: ignore[return-value]

    @property
    def alpha(self) -> float:
        return 1.0 if self.role == "new" else 0.55

    def label(self, name: str, compare: bool) -> str:
        return f"{name} ({self.role})" if compare else name


def drone_colours(names: Iterable[str]) -> dict[str, str]:
    """A colour per drone, by sorted name (the same in every picture of both builds)."""
    return {n: PALETTE[i % len(PALETTE)] for i, n in enumerate(sorted(set(names)))}


@contextmanager
def figure(width: float, height: float) -> Iterator[Any]:
    """A fresh `Figure` of `width` × `height` inches under the pictures' rc settings."""
    import matplotlib
    from matplotlib.figure import Figure

    with matplotlib.rc_context(cast(Any, RC)):
        yield Figure(figsize=(width, height), dpi=100)


def margins(fig: Any, left: float, right: float, bottom: float = 0.5, top: float = 0.35) -> None:
    """Fixed margins in inches (a constrained layout would cost a third of the drawing)."""
    width, height = fig.get_size_inches()
    fig.subplots_adjust(
        left=left / width, right=1 - right / width, bottom=bottom / height, top=1 - top / height
    )


def svg_bytes(fig: Any) -> bytes:
    """The figure as deterministic SVG (call inside `figure()`)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": "missionc"})
    return buf.getvalue()
