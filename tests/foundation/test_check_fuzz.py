"""The loader's only outcomes are a Mission or located diagnostics, within seconds: a
mutation fuzzer over every fixture (bench/fuzz_cases.py), a few hundred fixed cases in the
default run (`make fuzz` runs thousands and builds what `check` accepts)."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bench.fuzz_cases import GEO, SEEDS, check_outcome, mutated, mutated_csv

SETTINGS = settings(
    max_examples=250,
    deadline=None,
    database=None,
    derandomize=True,  # the same cases in every run: a failure is reproducible
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


@SETTINGS
@given(mutated())
def test_mutations_of_the_fixtures_end_in_a_mission_or_located_diagnostics(text: str) -> None:
    check_outcome(text)


@settings(SETTINGS, max_examples=60)
@given(st.binary(max_size=400))
def test_random_bytes(data: bytes) -> None:
    check_outcome(data.decode("utf-8", errors="replace"))


def test_every_seed_checks_or_gives_located_diagnostics() -> None:
    outcomes = {name: check_outcome(text) for name, text in SEEDS.items()}
    assert all(o.mission is not None for n, o in outcomes.items() if "invalid" not in n)
    assert all(o.codes for n, o in outcomes.items() if "invalid" in n)


@settings(SETTINGS, max_examples=80)
@given(mutated_csv())
def test_mutations_of_the_tower_csv_end_in_a_mission_or_located_diagnostics(
    files: dict[str, bytes],
) -> None:
    check_outcome(GEO, files)
