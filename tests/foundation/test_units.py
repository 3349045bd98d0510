from __future__ import annotations

import pytest

from missionc.syntax.units import Dim, to_si


@pytest.mark.parametrize(
    ("value", "dim", "si"),
    [
        (5, Dim.TIME, 5.0),
        ("2 min", Dim.TIME, 120.0),
        ("10 m", Dim.LENGTH, 10.0),
        ("15 ft", Dim.LENGTH, 4.572),
        ("36 km/h", Dim.SPEED, 10.0),
        ("1 g", Dim.ACCEL, 9.80665),
        ("0.5", Dim.LENGTH, 0.5),
        ("1e2 ms", Dim.TIME, 0.1),
    ],
)
def test_conversion(value: object, dim: Dim, si: float) -> None:
    assert to_si(value, dim) == pytest.approx(si)


@pytest.mark.parametrize(
    ("value", "dim"),
    [
        ("2 kg", Dim.TIME),
        ("m", Dim.LENGTH),
        (True, Dim.TIME),
        ("5 s", Dim.LENGTH),
        (float("inf"), Dim.TIME),
        ([1], Dim.TIME),
    ],
)
def test_rejects(value: object, dim: Dim) -> None:
    with pytest.raises(ValueError):
        to_si(value, dim)
