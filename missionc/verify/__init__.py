"""Verification stage: exact STL robustness at T_s, safety between samples, dynamic limits.

`verify(mission, plan, trajectory) -> Verdict`; `require_verified(...)` raises MissionError
(MC4xx) unless satisfied; `check_safety(mission, times, positions) -> list[Diagnostic]` for
any sampled paths (linear between samples).
"""

from __future__ import annotations

from missionc.verify.limits import check_limits
from missionc.verify.safety import check_safety
from missionc.verify.verifier import require_verified, trajectory_signals, verify

__all__ = ["check_limits", "check_safety", "require_verified", "trajectory_signals", "verify"]
