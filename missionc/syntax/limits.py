"""The limits of what `missionc check` reads, each with the reason it is where it is.

Input: none (constants and small predicates). Output: the numbers the loader, the formula
parser and the checker compare against before doing work that grows with the input, so that
every input ends in a Mission or in diagnostics within seconds and bounded memory.

Every limit sits well above what a real mission uses (a contractor's day: one line of up to
about 100 km, a fleet of a few drones) and well below what would make `check` or `build`
slow or fail. A limit is a diagnostic with its code and a hint, never a crash:
MC107 (the file), MC108 (a formula), MC103 (a number), MC240 (how many objects).
"""

from __future__ import annotations

import math
import re

from missionc.syntax.units import Dim

MAX_FILE_BYTES = 1 << 20
"""1 MiB per input file. A 100-tower line written out by hand is about 10 KB; the largest
mission this project builds (40 spans, 10 drones) is under 4 KB. A larger file is almost
certainly not a mission file (a log, a binary, a device)."""

MAX_YAML_DEPTH = 32
"""Nesting of mappings and lists, aliases expanded. A mission file nests 4 deep (a list of
drones, a drone, a vector); 32 leaves room for any layout and keeps every recursive walk far
from Python's recursion limit."""

MAX_YAML_NODES = 50_000
"""Values (nodes) after alias expansion. An alias points at a subtree without copying it;
expanded, ten nested levels of nine aliases are 9^10 nodes from one kilobyte (a "billion
laughs"). A 40-span line with ten drones is about 1,000 nodes, 2,000 towers written out
16,000; at 50,000 the loader and the schema take a few seconds."""

MAX_FORMULA_LENGTH = 4000
"""Characters of one STL requirement. The paper's requirements are under 100 characters; a
requirement per drone of a 100-drone fleet joined by `and` stays under 4,000."""

MAX_FORMULA_DEPTH = 40
"""Nesting of a formula: operators inside operators (a chain `a and b and c ...` is one
level, an arithmetic chain `x + y + ...` one level per operator). Lowering, the evaluators and
the NLP's expression graphs walk formulas recursively; 40 levels is far below the stack they
need and far above what a person writes."""

MAX_NAME_LENGTH = 64
"""Characters of a name (mission, drone, region, event). A mission name is the build
folder's name and a drone name a folder inside it; with the generated target names and the
replan folders, paths stay far below the 255 bytes a file name may have."""

MAX_DRONES = 100
"""Drones of a fleet. The assignment and the separation constraints grow with the square of
the fleet; a contractor's crew flies a handful. 100 keeps `check` (pads apart, pairwise) well
under a second."""

MAX_TOWERS = 2_000
"""Towers of a `powerline` section: 100 km of line at 50 m spans."""

MAX_TARGETS = 10_000
"""Targets, given or generated: 100 km of shield wire at 10 m spacing."""

MAX_OBSTACLES = 40_000
"""Obstacle boxes, given or generated (towers and wire pieces): 100 km of one wire in
5 m pieces, twice over."""

MAX_WIRE_POINTS = 200_000
"""Points kept to draw the wires (one every 5 m): 100 km of line, two wires."""

MAX_DIAGNOSTICS = 100
"""Diagnostics reported for one file; the rest are counted in a note. A file with thousands
of errors is the wrong file, and listing them all would take longer than fixing the first."""

MAGNITUDE: dict[Dim, tuple[float, str]] = {
    Dim.LENGTH: (1.0e6, "m: a mission's local frame spans a few km, never 1000"),
    Dim.TIME: (1.0e7, "s: about 116 days, and a mission is flown in hours"),
    Dim.SPEED: (340.0, "m/s: the speed of sound, faster than any multirotor"),
    Dim.ACCEL: (1000.0, "m/s²: about 100 g"),
    Dim.NUMBER: (1.0e9, ": a billion"),
}
"""The largest magnitude of a quantity of each dimension (SI, its unit and why): a value
beyond it is a typing error, and would overflow or lose all precision in the solvers
(squared lengths, samples over the horizon, leg times)."""

MAX_FORMULA_CONSTANT = 1.0e6
"""The largest magnitude of a number in a formula: signals are metres, m/s and diverter
counts of a mission whose frame spans at most `MAGNITUDE[Dim.LENGTH]`."""

MAX_CAPACITY = 1000
"""Diverters per sortie. A drone carries a few; the assignment's payload rows use it as a
coefficient, where 10^400 is not a number."""

MIN_DYNAMIC: dict[Dim, tuple[float, str]] = {
    Dim.SPEED: (0.01, "m/s (1 cm/s)"),
    Dim.ACCEL: (0.01, "m/s² (1 cm/s²)"),
}
"""The smallest velocity and acceleration limit of a drone on an axis: a slower multirotor is
a typing error, and the leg times of one (at 1e-300 m/s²) overflow the assignment's integer
periods; at these bounds a leg across the largest frame is 10^10 periods, well inside."""

MIN_PERIOD = 0.01
"""s: the shortest motion period. An autopilot cannot follow waypoints 10 ms apart."""

MIN_SAMPLE = 0.001
"""s: the shortest sample period of the verifier and the smooth robustness."""

MAX_SAMPLES_PER_PERIOD = 1000
"""Samples in one motion period: the sampled signals are arrays of this many rows a period."""

MAX_SAMPLES = 5_000_000
"""Samples over the horizon: each drone's sampled trajectory is held in memory at once."""

NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
"""The one pattern of names, matched whole (`NAME.fullmatch`: `$` in a search would accept a
final newline); the schema's `$defs/name` pattern is this one between `^` and `$`."""


def is_name(text: object) -> bool:
    """Whether `text` is a valid name: the whole of it matches `NAME`, within the length."""
    return (
        isinstance(text, str) and len(text) <= MAX_NAME_LENGTH and NAME.fullmatch(text) is not None
    )


def beyond_float(value: object) -> bool:
    """Whether a YAML number is not a finite float (NaN, ±inf, an integer too large)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return not math.isfinite(float(value))
    except OverflowError:  # an integer beyond the float range
        return True


def magnitude_problem(value: float, dim: Dim) -> str | None:
    """Why `value` (SI) is out of range for its dimension, or None when it is within."""
    limit, why = MAGNITUDE[dim]
    if abs(value) > limit:
        return f"{value:g} is beyond the largest {dim.value} missionc accepts, {limit:g} {why}"
    return None
