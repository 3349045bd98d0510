"""The facts the pictures take from a build's plan and flights.

Input: a `BuildData`. Output: positions to draw (the dense flight thinned to five points a
period: the primitives are smooth, the picture is not sharper with more), who installs each
target, and the sortie blocks of the timeline.
"""

from __future__ import annotations

from dataclasses import dataclass

from missionc.review.build_data import BuildData, FloatArray
from missionc.vehicle.clock import samples_per_period

POINTS_PER_PERIOD = 5


def thin_flights(b: BuildData) -> tuple[FloatArray, dict[str, FloatArray]]:
    """Times [K] and, per drone, positions [K, 3] a fifth of a period apart (the last sample
    kept)."""
    times, pos = b.flights
    per = samples_per_period(b.trajectory.period, b.sample_period)
    stride = max(1, per // POINTS_PER_PERIOD)
    keep = list(range(0, len(times), stride))
    if keep[-1] != len(times) - 1:
        keep.append(len(times) - 1)
    return times[keep], {d: p[keep] for d, p in sorted(pos.items())}


def flight_paths(b: BuildData) -> dict[str, FloatArray]:
    """Per drone, the positions to draw (see `thin_flights`)."""
    return thin_flights(b)[1]


def target_drones(b: BuildData) -> dict[str, str]:
    """target → the drone that installs it."""
    return {v.target: d for d, _k, v in b.plan.visits()}


@dataclass(frozen=True, slots=True)
class Block:
    """A stretch of a drone's timeline: `kind` is flight, install or refill."""

    drone: str
    kind: str
    start: float
    end: float
    label: str


def timeline_blocks(b: BuildData) -> list[Block]:
    """Flights (take-off to landing), installs (each hold) and refills of every sortie."""
    out: list[Block] = []
    for dp in b.plan.drones:
        for s in dp.sorties:
            out.append(Block(dp.drone, "flight", s.takeoff, s.land, f"#{s.index}"))
            out += [Block(dp.drone, "install", v.start, v.end, v.target) for v in s.visits]
            if s.refill_end > s.land:
                out.append(Block(dp.drone, "refill", s.land, s.refill_end, s.end_station))
    return out
