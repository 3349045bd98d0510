"""Reviewing a build: what changed between two builds, a text form of the MCAP log, pictures
and a self-contained HTML report.

Everything here reads a build from its data files (`manifest.json`, `state/plan.json`,
`state/trajectory.json`, the `/scene` of `trajectory.mcap`, the mission files), never from
the solvers, so an old build folder (checked out from git, say) is read as it is.

- `build_files.py`: a build folder (or the files of a build in memory) as a mapping of
  relative paths to bytes, and its sub-builds (`replan/<event>/`, `contingencies/<row>/`);
- `build_data.py`: those files → `BuildData` (manifest, Plan IR, Trajectory IR, the scene);
- `diff.py` → `BuildDiff`, rendered by `diff_render.py` (human, markdown, json);
- `dump.py`: one line per MCAP message, for `git diff` through a textconv driver;
- `pictures/`: top view, profile along the line, timeline (deterministic SVG);
- `report.py`: `report.html`; `views.py`: the pictures and report a build writes.
"""
