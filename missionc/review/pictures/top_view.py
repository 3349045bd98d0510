"""The top view: towers, wires, keep-clear boxes, stations, targets coloured by the drone
that installs them, and each drone's path (east/north, metres, equal scale).

Input: one build (or an old and a new one on the same axes) and the drone colours.
Output: drawing on a matplotlib Axes.
"""

from __future__ import annotations

from typing import Any

from matplotlib.patches import Polygon, Rectangle

from missionc.review.build_data import Box2, BuildData
from missionc.review.pictures.paths import flight_paths, target_drones
from missionc.review.pictures.style import (
    KEEP_CLEAR,
    STATION,
    TOWER,
    UNASSIGNED,
    WIRE,
    Look,
    margins,
)


def _rect(box: Box2, **kw: Any) -> Rectangle | Polygon:
    """The box from above: its outline when it is turned, else its rectangle."""
    if box.outline:
        return Polygon(box.outline, closed=True, **kw)
    return Rectangle((box.lo[0], box.lo[1]), box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], **kw)


def draw_scene(ax: Any, b: BuildData) -> None:
    """What does not move: workspace, keep-clear boxes, towers, wires, stations, homes."""
    s = b.scene
    if s.workspace is not None:
        ax.add_patch(_rect(s.workspace, fill=False, ec="#aaaaaa", ls=":", lw=0.8))
    for _, box in s.obstacles:
        ax.add_patch(_rect(box, fc=KEEP_CLEAR, ec="none", alpha=0.18))
    for name, box in s.stations:
        ax.add_patch(_rect(box, fc=STATION, ec=STATION, alpha=0.25, lw=0.8))
        ax.annotate(
            name,
            ((box.lo[0] + box.hi[0]) / 2, box.lo[1]),
            ha="center",
            va="top",
            fontsize=8,
            color=STATION,
            xytext=(0, -2),
            textcoords="offset points",
        )
    for _, box in s.homes:
        ax.add_patch(_rect(box, fill=False, ec=STATION, ls="--", lw=0.6))
    for _, pts in s.wires:
        ax.plot(pts[:, 0], pts[:, 1], color=WIRE, lw=0.9)
    for name, box in s.towers:
        ax.add_patch(_rect(box, fc=TOWER, ec=TOWER))
        ax.annotate(
            name,
            (box.hi[0], box.hi[1]),
            fontsize=7,
            color=TOWER,
            xytext=(2, 2),
            textcoords="offset points",
        )


def draw_plan(ax: Any, b: BuildData, colours: dict[str, str], look: Look, compare: bool) -> None:
    """Targets coloured by their drone, and the paths flown."""
    owner = target_drones(b)
    for name, box in b.scene.targets:
        colour = colours.get(owner.get(name, ""), UNASSIGNED)
        ax.add_patch(
            _rect(
                box,
                fc=colour if look.role == "new" else "none",
                ec=colour,
                lw=0.8,
                ls=look.linestyle,
                alpha=look.alpha,
            )
        )
    for drone, pos in flight_paths(b).items():
        ax.plot(
            pos[:, 0],
            pos[:, 1],
            color=colours[drone],
            lw=1.1,
            ls=look.linestyle,
            alpha=look.alpha,
            label=look.label(drone, compare),
        )
        ax.plot(pos[:1, 0], pos[:1, 1], marker="o", ms=3.5, color=colours[drone], alpha=look.alpha)


def draw_top_view(fig: Any, builds: list[tuple[BuildData, Look]], colours: dict[str, str]) -> None:
    ax = fig.add_subplot()
    margins(fig, left=0.75, right=1.05)
    compare = len(builds) > 1
    draw_scene(ax, builds[-1][0])
    for b, look in builds:
        draw_plan(ax, b, colours, look, compare)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(f"{builds[-1][0].mission}: top view")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, framealpha=0.8)
