"""`make bench` entry of the robustness sweep (bench/sweep.py: 30 generated missions, seed 1)."""

from __future__ import annotations

from bench.sweep import main

__all__ = ["main"]
