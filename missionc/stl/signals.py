"""Sampled signals that an STL spec is evaluated on, and the plan-derived discrete signals.

Input: common sample times [K] (uniform, t_k = t_0 + k·T_s), per drone positions and
velocities [K, 3] (from the trajectory), and from the plan: the payload count [K] and the time
of the drone's final landing. Output: a `Signals` container read by the evaluators.

Payload convention (left-continuous): payload(t) = capacity − #{visits of the current sortie
whose end < t}; it is reset to capacity for t > refill_end of a sortie followed by another.
An event takes effect just after its instant, so a predicate held on the closed visit window
[start, end] still sees the diverter on board, and the drop is seen between the sample at
`end` and the next one.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Mission
from missionc.ir.plan import Plan

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Signals:
    """Samples of every drone on the common grid `times` [K]."""

    times: FloatArray
    positions: Mapping[str, FloatArray]
    velocities: Mapping[str, FloatArray]
    payload: Mapping[str, FloatArray]
    finish: Mapping[str, float]

    def __post_init__(self) -> None:
        k = self.times.shape[0]
        if self.times.ndim != 1 or k < 1:
            raise ValueError("times must be a non-empty 1-D array")
        if k > 1:
            steps = np.diff(self.times)
            if np.ptp(steps) > 1e-9 * max(1.0, float(self.times[-1])) or steps[0] <= 0:
                raise ValueError("sample times must be uniform and increasing")
        for name, group in (("positions", self.positions), ("velocities", self.velocities)):
            for d, arr in group.items():
                if arr.shape != (k, 3):
                    raise ValueError(f"{name}[{d}] has shape {arr.shape}, expected ({k}, 3)")
        for d, arr in self.payload.items():
            if arr.shape != (k,):
                raise ValueError(f"payload[{d}] has shape {arr.shape}, expected ({k},)")

    @property
    def n_samples(self) -> int:
        return int(self.times.shape[0])

    @property
    def sample_period(self) -> float:
        """T_s (1.0 for a single sample, which no interval can tell apart)."""
        if self.n_samples < 2:
            return 1.0
        return float(self.times[1] - self.times[0])

    def position(self, drone: str) -> FloatArray:
        try:
            return self.positions[drone]
        except KeyError:
            raise ValueError(f"no positions for drone `{drone}`") from None

    def velocity(self, drone: str) -> FloatArray:
        try:
            return self.velocities[drone]
        except KeyError:
            raise ValueError(f"no velocities for drone `{drone}`") from None

    def payload_of(self, drone: str) -> FloatArray:
        try:
            return self.payload[drone]
        except KeyError:
            raise ValueError(f"no payload signal for drone `{drone}`") from None


def payload_signal(mission: Mission, plan: Plan, drone: str, times: FloatArray) -> FloatArray:
    """payload(drone)(t) at `times` [K] (float counts) from the plan's sorties.

    Capacity at the start; −1 just after the end of each visit; back to capacity just after
    the refill_end of every sortie that another sortie follows. A drone without a plan keeps
    its capacity."""
    cap = float(mission.drone(drone).capacity)
    out = np.full(times.shape, cap, dtype=np.float64)
    plans = [p for p in plan.drones if p.drone == drone]
    if not plans:
        return out
    sorties = sorted(plans[0].sorties, key=lambda s: s.index)
    lower = -np.inf
    for i, s in enumerate(sorties):
        upper = s.refill_end if i + 1 < len(sorties) else np.inf
        ends = np.sort(np.array([v.end for v in s.visits], dtype=np.float64))
        mask = (times > lower) & (times <= upper)
        out[mask] = cap - np.searchsorted(ends, times[mask], side="left")
        lower = upper
    return out


def finish_time(plan: Plan, drone: str) -> float:
    """When the drone's last sortie lands (0 for a drone that does not fly)."""
    for p in plan.drones:
        if p.drone == drone:
            return float(p.finish)
    return 0.0


def signals_from_plan(
    mission: Mission,
    plan: Plan,
    times: FloatArray,
    positions: Mapping[str, FloatArray],
    velocities: Mapping[str, FloatArray] | None = None,
) -> Signals:
    """Signals of every drone of `positions`, with payload and finish derived from the plan.

    Velocities default to finite differences of the positions (central, one-sided at ends)."""
    vel: dict[str, FloatArray] = {}
    for d, p in positions.items():
        if velocities is not None and d in velocities:
            vel[d] = np.asarray(velocities[d], dtype=np.float64)
        elif p.shape[0] > 1:
            vel[d] = np.gradient(p, times, axis=0)
        else:
            vel[d] = np.zeros_like(p)
    return Signals(
        times=np.asarray(times, dtype=np.float64),
        positions={d: np.asarray(p, dtype=np.float64) for d, p in sorted(positions.items())},
        velocities=dict(sorted(vel.items())),
        payload={d: payload_signal(mission, plan, d, times) for d in sorted(positions)},
        finish={d: finish_time(plan, d) for d in sorted(positions)},
    )
