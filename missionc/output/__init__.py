"""The build output folder: written so that a build is never lost, compared for `--check`,
and files read back as data.

- `folder.write_atomically(target, files)`: `DIR/<mission>/` replaced in one step under a
  lock (`lock`, `swap`); MC504–MC506 when it cannot be.
- `compare.differences(target, files, verify_later)`: what `build --check` lists.
- `files`: regular files only, inside a folder, never through a symbolic link.
"""

from missionc.output.compare import UNSTABLE, differences
from missionc.output.folder import write_atomically

__all__ = ["UNSTABLE", "differences", "write_atomically"]
