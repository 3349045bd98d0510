"""The pictures and `report.html` every build writes, and the report in a real browser."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path
from urllib.parse import unquote

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
PICTURES = ("pictures/profile.svg", "pictures/timeline.svg", "pictures/top.svg")


def test_pictures_are_written_and_deterministic_svg(mockup_build: Path) -> None:
    for rel in PICTURES:
        text = (mockup_build / rel).read_text(encoding="utf-8")
        assert text.startswith("<?xml") and "<svg" in text
        assert "<dc:date>" not in text  # no timestamp
        for drone in ("d1", "d2", "d3"):
            assert f">{drone}<" in text, (rel, drone)  # text kept as text: the labels
    top = (mockup_build / "pictures/top.svg").read_text()
    for name in ("tw1", "tw2", "rs1", "rs2"):
        assert f">{name}<" in top
    timeline = (mockup_build / "pictures/timeline.svg").read_text()
    assert ">d1_lost<" in timeline and "horizon 120 s" in timeline
    # the event's replan has its own pictures and report; the nominal report links to it
    assert (mockup_build / "replan/d1_lost/pictures/top.svg").is_file()
    assert (mockup_build / "replan/d1_lost/report.html").is_file()


def test_report_is_self_contained(mockup_build: Path) -> None:
    html = (mockup_build / "report.html").read_text(encoding="utf-8")
    assert "<script" not in html
    assert not re.search(r"""(src|href)=["']?(https?:|//)""", html)
    assert html.count("<svg") == 3
    for rel in re.findall(r'[^:]href="([^"#][^"]*)"', html):
        assert (mockup_build / unquote(rel)).is_file(), rel
    assert 'href="replan/d1_lost/report.html"' in html
    for clause in ("dis[d1,d2]", "tr[s01_sw_01]", "req[ceiling]"):
        assert clause in html
    for sortie_file in ("d1/sortie-0.waypoints", "d2/sortie-1.plan"):
        assert f'href="{sortie_file}"' in html


def _screenshot(page: Path, png: Path, profile: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [
            str(CHROMIUM),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={profile}",
            f"--screenshot={png}",
            "--window-size=1200,1800",
            page.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        env={"PATH": "/usr/bin:/bin", "HOME": str(profile)},
    )


def test_report_renders_in_chromium(mockup_build: Path, tmp_path: Path) -> None:
    if not CHROMIUM.exists():
        pytest.skip(
            "no /usr/bin/chromium: `make test` installs Debian's chromium with apt-get; "
            "here that was not possible (not root, no apt-get, or no package registry)"
        )
    from PIL import Image

    site = tmp_path / "site"
    shutil.copytree(mockup_build, site)  # the page is read where a user opens it
    png = tmp_path / "report.png"
    r = _screenshot(site / "report.html", png, tmp_path / "profile")
    assert r.returncode == 0 and png.is_file(), r.stderr[-2000:]
    pixels = np.asarray(Image.open(png).convert("L"), dtype=np.float64)
    assert pixels.shape == (1800, 1200)
    assert pixels.std() > 20.0, "the screenshot is blank"
    # the pictures are drawn: the page has more than text (many distinct grey levels)
    assert len(np.unique(pixels)) > 64
