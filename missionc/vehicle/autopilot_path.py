"""How far the autopilot's flown path may stray from the trajectory, and the constants of the
autopilot path model.

Input: the mission's export options. Output: the margin the trajectory NLP keeps for the
autopilot's straight legs (`autopilot_margin`), the half-width of the take-off and landing
columns (`column_half_width`), the height above the landing spot from which NAV_LAND lands by
itself (`LAND_FLARE`) and the slowest leg speed an autopilot is asked for (`MIN_LEG_SPEED`).
"""

from __future__ import annotations

from missionc.ir.mission import Mission

COORDINATE_RESOLUTION = 0.02
"""m: what 1e-7 degree and millimetre altitudes can represent (≈ 1.1 cm, rounded up): the
finest path tolerance the mission files can keep (MC503)."""

MIN_LEG_SPEED = 0.2
"""m/s: slowest leg speed an autopilot is asked for (ArduPilot ignores slower speeds)."""


LAND_FLARE = 1.0
"""m: waypoints follow the trajectory's descent down to this height above the landing spot;
NAV_LAND flies the last part at the firmware's landing speed."""


MARGIN_TOLERANCE_CAP = 1.0
"""m: the most of `export.path_tolerance` the NLP's margins make room for. A coarser tolerance
cannot be absorbed by margins (Γ + 2·tol would not fit the geometry); emission's exact check of
the autopilot path (MC501) then reports it."""


def autopilot_margin(mission: Mission) -> float:
    """How far the autopilot's straight legs may stray from the trajectory, as the NLP's
    margins account for it: the path tolerance, at most `MARGIN_TOLERANCE_CAP`."""
    return min(mission.export.path_tolerance, MARGIN_TOLERANCE_CAP)


COLUMN_TOLERANCE_CAP = 0.4
"""m: tolerances above this give the columns the half-width of this one (0.1 m)."""


def column_half_width(mission: Mission) -> float:
    """Half-width of the take-off and landing columns: a quarter of the path tolerance, so the
    column's corners (and the landing point, also in it) stay within the tolerance of the spot
    that the waypoint reduction measures from (at most 0.1 m: a column, not a corridor)."""
    return min(mission.export.path_tolerance, COLUMN_TOLERANCE_CAP) / 4.0
