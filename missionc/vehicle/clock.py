"""The mission clock: times in seconds as waypoint indices (every period T) and sample
indices (every sample period T_s).

Input: times and the mission's `Timing` (or its two periods). Output: integer indices (or
times on the period grid). Every rounding of a time to periods or samples is written here
once, with its tolerance: plan times are exact multiples of T (`periods_in` refuses any
other), durations round up to whole periods (`periods`; `ceil_to_period` in seconds) and
elapsed times down (`periods_down`; `floor_to_period`), STL intervals cover the samples
inside them (`sample_span`), and a dense time is its nearest sample (`nearest_index`).
With `timing.start`, a mission time is also a wall-clock time (`wall_time`, `epoch_ns`).
"""

from __future__ import annotations

import datetime
import math

import numpy as np
from numpy.typing import NDArray

from missionc.ir.mission import Timing

FloatArray = NDArray[np.float64]

ROUND_TOLERANCE = 1e-9
"""Relative float noise forgiven when a time is rounded to whole periods or samples."""


def divides(step: float, span: float) -> bool:
    """Whether `span` is a whole number (at least one) of `step`s, to ROUND_TOLERANCE."""
    n = round(span / step)
    return n >= 1 and abs(n * step - span) <= ROUND_TOLERANCE * max(1.0, span)


def samples_per_period(period: float, sample_period: float) -> int:
    """Dense samples per motion period, S = T / T_s (ValueError unless T_s divides T)."""
    if not divides(sample_period, period):
        raise ValueError(f"period {period} is not a multiple of the sample period {sample_period}")
    return round(period / sample_period)


def periods_in(time: float, period: float) -> int:
    """Waypoint index of a plan time (plan times are multiples of T; ValueError otherwise)."""
    k = round(time / period)
    if abs(k * period - time) > 1e-6 * max(1.0, period):
        raise ValueError(f"plan time {time} is not a multiple of the period {period}")
    return k


def n_periods(timing: Timing) -> int:
    """N: motion periods in the horizon (waypoints 0..N)."""
    return periods_in(timing.horizon, timing.period)


def nearest_index(time: float, step: float) -> int:
    """Index of the grid point (every `step`) nearest to `time`."""
    return round(time / step)


def periods(seconds: FloatArray | float, period: float) -> NDArray[np.int64]:
    """Seconds rounded up to whole periods (a hair of tolerance against float noise)."""
    return np.ceil(np.asarray(seconds, dtype=np.float64) / period - ROUND_TOLERANCE).astype(
        np.int64
    )


def periods_down(seconds: float, period: float) -> int:
    """Whole periods elapsed at `seconds` (rounded down, a hair of tolerance)."""
    return math.floor(seconds / period + ROUND_TOLERANCE)


def ceil_to_period(seconds: float, period: float) -> float:
    """The first multiple of the period at or after `seconds` (`periods`, in seconds)."""
    return int(periods(seconds, period)) * period


def floor_to_period(seconds: float, period: float) -> float:
    """The last multiple of the period at or before `seconds` (`periods_down`, in seconds)."""
    return periods_down(seconds, period) * period


def sample_span(lo: float, hi: float, sample_period: float) -> tuple[int, int]:
    """Sample indices [ka, kb] inside the time interval [lo, hi] (a hair of tolerance)."""
    return (
        math.ceil(lo / sample_period - ROUND_TOLERANCE),
        math.floor(hi / sample_period + ROUND_TOLERANCE),
    )


def wall_start(text: str) -> datetime.datetime:
    """`timing.start` read: an ISO 8601 date and time with its UTC offset (ValueError for
    one without an offset, or a date that does not exist)."""
    start = datetime.datetime.fromisoformat(text)
    if start.utcoffset() is None:
        raise ValueError("it has no UTC offset")
    return start


def wall_time(timing: Timing, t: float) -> datetime.datetime | None:
    """The wall-clock time (in the offset of `timing.start`) of mission time t, or None
    when the mission has no start time."""
    if timing.start is None:
        return None
    return wall_start(timing.start) + datetime.timedelta(seconds=t)


def epoch_ns(timing: Timing) -> int:
    """Nanoseconds since the Unix epoch of t = 0: `timing.start`, or 0 without one (log
    times are then the mission clock's)."""
    if timing.start is None:
        return 0
    start = wall_start(timing.start)
    whole = int(start.timestamp())
    return whole * 1_000_000_000 + start.microsecond * 1000
