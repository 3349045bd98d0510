"""The timeline: a Gantt chart of the sorties of every drone on the mission clock, with the
install holds and the refills as blocks, the horizon and the events.

Input: one build (or an old and a new one: two lanes per drone) and the drone colours.
Output: drawing on a matplotlib Axes.
"""

from __future__ import annotations

from typing import Any

from missionc.review.build_data import BuildData
from missionc.review.pictures.paths import timeline_blocks
from missionc.review.pictures.style import EVENT, Look, margins

LANE = 0.8


def draw_lane(
    ax: Any,
    b: BuildData,
    rows: dict[str, float],
    height: float,
    colours: dict[str, str],
    look: Look,
) -> None:
    """The blocks of one build, drone `d` centred at `rows[d]`."""
    for blk in timeline_blocks(b):
        y = rows[blk.drone] - height / 2
        width = blk.end - blk.start
        if blk.kind == "flight":
            ax.broken_barh(
                [(blk.start, width)],
                (y, height),
                fc=colours[blk.drone],
                alpha=0.3 * look.alpha,
                ec=colours[blk.drone],
                lw=0.6,
                ls=look.linestyle,
            )
            ax.text(
                blk.start + 0.5,
                rows[blk.drone],
                blk.label,
                va="center",
                ha="left",
                fontsize=7,
                alpha=look.alpha,
            )
        elif blk.kind == "install":
            ax.broken_barh(
                [(blk.start, width)],
                (y, height),
                fc=colours[blk.drone],
                alpha=look.alpha,
                ec="none",
            )
        else:
            ax.broken_barh(
                [(blk.start, width)],
                (y, height),
                fc="#eeeeee",
                ec="#888888",
                hatch="////",
                lw=0.5,
                alpha=look.alpha,
            )


def draw_timeline(fig: Any, builds: list[tuple[BuildData, Look]], colours: dict[str, str]) -> None:
    ax = fig.add_subplot()
    margins(fig, left=0.85, right=0.25)
    drones = sorted(colours)
    compare = len(builds) > 1
    ticks: list[tuple[float, str]] = []
    for i, (b, look) in enumerate(builds):
        offset = (i - (len(builds) - 1) / 2) * LANE / len(builds)
        rows = {d: len(drones) - 1 - j - offset for j, d in enumerate(drones)}
        draw_lane(ax, b, rows, LANE / len(builds) * 0.9, colours, look)
        ticks += [(rows[d], look.label(d, compare)) for d in drones]
    ticks.sort()
    ax.set_yticks([t for t, _ in ticks], [n for _, n in ticks])
    ax.set_ylim(-0.6, len(drones) - 0.4)
    end = 0.0
    labelled: set[tuple[str, float]] = set()
    for b, look in builds:
        end = max(end, b.horizon)
        ax.axvline(b.horizon, color="#444444", lw=1.0, ls=look.linestyle)
        if ("horizon", b.horizon) not in labelled:
            labelled.add(("horizon", b.horizon))
            ax.annotate(
                f"horizon {b.horizon:g} s",
                (b.horizon, len(drones) - 0.4),
                fontsize=7,
                ha="right",
                va="bottom",
                xytext=(-2, 1),
                textcoords="offset points",
            )
        for ev in b.events:
            ax.axvline(ev.time, color=EVENT, lw=1.0, ls=look.linestyle, alpha=look.alpha)
            if (ev.name, ev.time) not in labelled:
                labelled.add((ev.name, ev.time))
                ax.annotate(
                    ev.name,
                    (ev.time, -0.6),
                    fontsize=7,
                    color=EVENT,
                    rotation=90,
                    ha="right",
                    va="bottom",
                    xytext=(-1, 2),
                    textcoords="offset points",
                )
    ax.set_xlim(0.0, end * 1.01)
    ax.set_xlabel("mission time (s)")
    ax.grid(axis="y", visible=False)
    ax.set_title(
        f"{builds[-1][0].mission}: sorties per drone (bars: flight, solid: install "
        "hold, hatched: refill)"
    )
