"""Bad input to the review commands: folders that are not builds, damaged files, fuzzed
mission files. A clear message and exit 2, never a traceback."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st
from review_cases import run_cli

from missionc.review.mission_items import item_changes, parse_wpl


def test_broken_build_folders_are_exit_2(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    base = pair_builds["base"]
    cases = {
        "empty-manifest": ("manifest.json", "{}\n"),
        "not-json": ("manifest.json", "not json"),
        "bad-state": ("state/plan.json", json.dumps({"schema_version": "1.0.0"})),
    }
    for name, (rel, text) in cases.items():
        copy = tmp_path / name
        shutil.copytree(base, copy)
        (copy / rel).write_text(text)
        r = run_cli("diff", str(base), str(copy))
        assert r.returncode == 2, (name, r.stdout, r.stderr)
        assert "error[MC60" in r.stderr and "Traceback" not in r.stderr, (name, r.stderr)


def test_unreadable_mission_file_is_a_change(pair_builds: dict[str, Path], tmp_path: Path) -> None:
    copy = tmp_path / "pair"
    shutil.copytree(pair_builds["base"], copy)
    (copy / "d1" / "sortie-0.waypoints").write_text("QGC WPL 110\n0\t1\tx\t16\n" + "a\t" * 12)
    r = run_cli("diff", str(pair_builds["base"]), str(copy))
    assert r.returncode == 1 and "unreadable" in r.stdout, r.stdout + r.stderr


ROW = st.tuples(
    st.sampled_from([16, 22, 21, 93, 178, 211]),
    st.floats(-90, 90, allow_nan=False),
    st.floats(-180, 180, allow_nan=False),
    st.floats(-100, 1000, allow_nan=False),
    st.floats(0, 100, allow_nan=False),
)


def _wpl(rows: list[tuple[int, float, float, float, float]]) -> bytes:
    lines = ["QGC WPL 110"]
    for i, (cmd, lat, lon, alt, p1) in enumerate(rows):
        lines.append(
            f"{i}\t0\t3\t{cmd}\t{p1:.6f}\t0.000000\t0.000000\t0.000000\t{lat:.7f}\t{lon:.7f}"
            f"\t{alt:.3f}\t1"
        )
    return ("\n".join(lines) + "\n").encode()


@settings(max_examples=60, deadline=None)
@given(st.lists(ROW, max_size=12), st.lists(ROW, max_size=12))
def test_item_changes_fuzz(
    a: list[tuple[int, float, float, float, float]], b: list[tuple[int, float, float, float, float]]
) -> None:
    x, y = _wpl(a), _wpl(b)
    assert item_changes(x, x, 0.0, 0.0) == ()
    changes = item_changes(x, y, 0.01, 0.01)
    # every item of either file is accounted for: kept (equal), changed, added or removed
    assert sum(1 for c in changes if c.old is not None) <= len(parse_wpl(x))
    assert sum(1 for c in changes if c.new is not None) <= len(parse_wpl(y))
    if changes == ():
        assert len(parse_wpl(x)) == len(parse_wpl(y))
