"""The views every build writes beside its artefacts: `pictures/*.svg` and `report.html`.

Input: the files of a finished build in memory (manifest, state, log, mission files; its
sub-builds included). Output: {relative path: bytes} to add to it. Drawn from the files
themselves, as `missionc diff` reads an old build, so both show the same thing.
"""

from __future__ import annotations

from collections.abc import Mapping

from missionc.review.build_data import read_build
from missionc.review.build_files import SubFiles, sub_builds
from missionc.review.pictures import build_pictures
from missionc.review.report import render_report

PICTURES_DIR = "pictures"
REPORT = "report.html"


def review_files(files: Mapping[str, bytes], where: str = "this build") -> dict[str, bytes]:
    """The pictures and the report of the build whose files are `files`."""
    b = read_build(files, where)
    pictures = build_pictures(b)
    out = {f"{PICTURES_DIR}/{name}": data for name, data in pictures.items()}
    out[REPORT] = render_report(b, pictures)
    return out


def build_views(files: Mapping[str, bytes]) -> dict[str, bytes]:
    """The views of a whole build: its own and those of each replan under `replan/<event>/`
    (the contingency rows under `contingencies/` get none: there may be dozens, and the
    build's report tabulates them). Not hashed into any manifest: they are drawn from it."""
    out: dict[str, bytes] = {}
    for sub in sub_builds(files):
        if sub.startswith("replan/"):
            views = review_files(SubFiles(files, sub), sub)
            out.update({f"{sub}/{rel}": data for rel, data in views.items()})
    out.update(review_files({**files, **out}))
    return out
