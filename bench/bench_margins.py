"""`make bench` entry of the hold-margin comparison (bench/geometry_margins.py: the fixtures,
the regression lines of tests/geometry and generated bent and sloped lines)."""

from __future__ import annotations

from bench.geometry_margins import main as _main


def main() -> None:
    _main([])


__all__ = ["main"]
