"""Closest approach of two drones that move linearly over a sample interval.

Input: the relative position r = p_a − p_b at the start and at the end of each interval
([M, 3] each). Output: the smallest distance over the interval and when it is reached (as a
fraction τ of the interval). The verifier's separation check between samples and the
trajectory stage's conflict search both read it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def closest_approach(r0: FloatArray, r1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Minimum of |r0 + τ(r1 − r0)| over τ in [0, 1] per row ([M, 3]) → (distance, τ)."""
    dr = r1 - r0
    den = np.sum(dr * dr, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(den > 0.0, -np.sum(r0 * dr, axis=1) / den, 0.0)
    tau = np.clip(tau, 0.0, 1.0)
    closest = r0 + tau[:, None] * dr
    return np.sqrt(np.sum(closest * closest, axis=1)), tau
