"""The profile along the line: altitude over distance along the line, with the towers, the
wires, the hold boxes of the targets (coloured by their drone), the stations on the ground
and each drone's path.

Input: one build (or an old and a new one) and the drone colours. Output: drawing on a
matplotlib Axes.
"""

from __future__ import annotations

from typing import Any

from matplotlib.patches import Rectangle

from missionc.review.build_data import BuildData
from missionc.review.pictures.line_axis import LineAxis, line_axis
from missionc.review.pictures.paths import flight_paths, target_drones
from missionc.review.pictures.style import STATION, TOWER, UNASSIGNED, WIRE, Look, margins


def _box(
    axis: LineAxis, lo: tuple[float, float, float], hi: tuple[float, float, float], **kw: Any
) -> Rectangle:
    from missionc.review.build_data import Box2

    s0, s1 = axis.box_range(Box2(lo, hi))
    return Rectangle((s0, lo[2]), max(s1 - s0, 0.05), hi[2] - lo[2], **kw)


def draw_profile_scene(ax: Any, b: BuildData, axis: LineAxis) -> None:
    s = b.scene
    for name, box in s.stations:
        ax.add_patch(_box(axis, box.lo, box.hi, fc=STATION, ec=STATION, alpha=0.25, lw=0.8))
        s0, s1 = axis.box_range(box)
        ax.annotate(
            name,
            ((s0 + s1) / 2, box.hi[2]),
            ha="center",
            va="bottom",
            fontsize=7,
            color=STATION,
            xytext=(0, 1),
            textcoords="offset points",
        )
    for name, box in s.towers:
        ax.add_patch(_box(axis, box.lo, box.hi, fc=TOWER, ec=TOWER))
        s0, s1 = axis.box_range(box)
        ax.annotate(
            name,
            ((s0 + s1) / 2, box.hi[2]),
            ha="center",
            va="bottom",
            fontsize=7,
            color=TOWER,
            xytext=(0, 1),
            textcoords="offset points",
        )
    for _, pts in s.wires:
        ax.plot(axis.project(pts[:, :2]), pts[:, 2], color=WIRE, lw=0.9)


def draw_profile_plan(
    ax: Any, b: BuildData, axis: LineAxis, colours: dict[str, str], look: Look, compare: bool
) -> None:
    owner = target_drones(b)
    for name, box in b.scene.targets:
        colour = colours.get(owner.get(name, ""), UNASSIGNED)
        ax.add_patch(
            _box(
                axis,
                box.lo,
                box.hi,
                fc=colour if look.role == "new" else "none",
                ec=colour,
                lw=0.7,
                ls=look.linestyle,
                alpha=0.6 * look.alpha,
            )
        )
    for drone, pos in flight_paths(b).items():
        ax.plot(
            axis.project(pos[:, :2]),
            pos[:, 2],
            color=colours[drone],
            lw=1.0,
            ls=look.linestyle,
            alpha=look.alpha,
            label=look.label(drone, compare),
        )


def draw_profile(fig: Any, builds: list[tuple[BuildData, Look]], colours: dict[str, str]) -> None:
    ax = fig.add_subplot()
    margins(fig, left=0.75, right=1.05)
    compare = len(builds) > 1
    axis = line_axis(builds[-1][0].scene)
    draw_profile_scene(ax, builds[-1][0], axis)
    for b, look in builds:
        draw_profile_plan(ax, b, axis, colours, look, compare)
    ax.set_xlabel("distance along the line (m)")
    ax.set_ylabel("altitude (m)")
    ax.set_ylim(bottom=0.0)
    ax.set_title(f"{builds[-1][0].mission}: profile along the line")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, framealpha=0.8)
