"""The mission clock and the leg-time estimate of the vehicle layer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from missionc.ir.mission import Timing
from missionc.vehicle.clock import (
    ceil_to_period,
    divides,
    floor_to_period,
    n_periods,
    nearest_index,
    periods,
    periods_down,
    periods_in,
    sample_span,
    samples_per_period,
)
from missionc.vehicle.legtime import axis_time, leg_time


def test_samples_per_period_needs_a_divisor() -> None:
    assert samples_per_period(1.0, 0.05) == 20
    assert divides(0.05, 1.0) and divides(0.1, 0.3) and not divides(0.3, 1.0)
    assert not divides(2.0, 1.0)  # a sample period longer than the period
    with pytest.raises(ValueError):
        samples_per_period(1.0, 0.3)


def test_plan_times_are_whole_periods() -> None:
    assert periods_in(42.0, 2.0) == 21
    assert periods_in(0.1 + 0.2, 0.1) == 3  # float noise is forgiven
    with pytest.raises(ValueError):
        periods_in(3.5, 2.0)
    assert n_periods(Timing(120.0, 5.0, 10.0, 2.0, 0.1)) == 60


def test_durations_round_up_and_elapsed_times_down() -> None:
    assert periods(2.0000000001, 1.0).tolist() == 2  # within the tolerance
    assert periods(2.001, 1.0).tolist() == 3
    assert periods(np.array([0.0, 0.5, 1.0]), 0.5).tolist() == [0, 1, 2]
    assert periods_down(2.9999999999, 1.0) == 3
    assert periods_down(2.999, 1.0) == 2


def test_times_round_to_the_period_grid_the_same_way() -> None:
    assert ceil_to_period(4.0000000001, 2.0) == 4.0  # within the tolerance
    assert ceil_to_period(4.001, 2.0) == 6.0
    assert ceil_to_period(0.0, 2.0) == 0.0
    assert floor_to_period(5.9999999999, 2.0) == 6.0
    assert floor_to_period(5.999, 2.0) == 4.0
    for t in (0.3, 1.7, 47.9, 48.0):
        assert ceil_to_period(t, 0.5) == int(periods(t, 0.5)) * 0.5
        assert floor_to_period(t, 0.5) == periods_down(t, 0.5) * 0.5


def test_an_interval_covers_the_samples_inside_it() -> None:
    assert sample_span(0.15, 1.0, 0.05) == (3, 20)
    assert sample_span(0.16, 0.99, 0.05) == (4, 19)
    lo, hi = sample_span(0.02, 0.03, 0.05)
    assert lo > hi  # empty
    assert nearest_index(0.149, 0.05) == 3


def test_leg_time_is_the_slowest_axis_of_the_estimate() -> None:
    v, a = (2.0, 2.0, 1.0), (1.0, 1.0, 1.0)
    c = (math.sqrt(3.0) - 1.0) / (2.0 * math.sqrt(3.0))
    factor = 60.0 * c * (2.0 * c * c - 3.0 * c + 1.0)
    expect = max(15.0 / 8.0 * 10.0 / 2.0, math.sqrt(factor * 10.0 / 1.0))
    assert leg_time((0.0, 0.0, 0.0), (10.0, 3.0, 0.0), v, a) == pytest.approx(expect)
    many = axis_time(np.array([[10.0, 3.0, 0.0], [0.0, 0.0, 4.0]]), np.array(v), np.array(a))
    assert many.shape == (2,)
    assert many[0] == leg_time((0.0, 0.0, 0.0), (10.0, 3.0, 0.0), v, a)
