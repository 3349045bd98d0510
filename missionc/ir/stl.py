"""STL IR: the mission's specification φ as named clauses over symbolic intervals.

Output of `missionc.stl.lower` (from the Mission IR, optionally specialised by a Plan), input
of the exact and smooth robustness evaluators. Intervals stay symbolic (seconds); they are
mapped to samples only when a signal is evaluated (see docs/stl.md).

Predicates are spatial (margins in metres: boxes, distances, comparisons of signals) or
discrete (payload counts and plan events: Boolean, robustness ±inf). φ is the conjunction of
the clauses of a Spec.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from missionc.ir.formula import ArithOp, CmpOp, SignalKind
from missionc.ir.mission import Box
from missionc.ir.solid import OrientedBox
from missionc.ir.span import NO_SPAN, Span

# ----------------------------------------------------------------------- signal expressions


@dataclass(frozen=True, slots=True)
class Sig:
    """A signal of one drone (x .. speed) or of two (dist); `payload` is not allowed here."""

    kind: SignalKind
    drones: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.drones) != self.kind.arity:
            raise ValueError(f"{self.kind.value} takes {self.kind.arity} drone(s)")
        if self.kind is SignalKind.PAYLOAD:
            raise ValueError("payload is a discrete signal: use PayloadCmp")


@dataclass(frozen=True, slots=True)
class Num:
    value: float


@dataclass(frozen=True, slots=True)
class Bin:
    op: ArithOp
    left: SExpr
    right: SExpr


SExpr = Sig | Num | Bin


# ------------------------------------------------------------------------------ predicates


@dataclass(frozen=True, slots=True)
class InBox:
    """Drone inside the closed box: robustness min of the six face margins (p − lo, hi − p).
    With `solid` (an obstacle turned in space) the box is that solid, its faces those of
    `missionc.ir.solid`, and `box` its axis-aligned bounding box."""

    drone: str
    box: Box
    region: str
    solid: OrientedBox | None = None

    @property
    def exact(self) -> OrientedBox:
        """The region's exact solid: `solid`, or the box (axis-aligned)."""
        return self.solid or OrientedBox.axis_aligned(self.box.lo, self.box.hi)


@dataclass(frozen=True, slots=True)
class OutBox:
    """Drone outside the box: the disjunction of the six faces, robustness
    max(lo − p, p − hi) = −(InBox margin); with `solid`, outside that solid (see InBox)."""

    drone: str
    box: Box
    region: str
    solid: OrientedBox | None = None

    @property
    def exact(self) -> OrientedBox:
        """The obstacle's exact solid: `solid`, or the box (axis-aligned)."""
        return self.solid or OrientedBox.axis_aligned(self.box.lo, self.box.hi)


@dataclass(frozen=True, slots=True)
class Distance:
    """‖p(d1) − p(d2)‖ ≥ r: robustness ‖p(d1) − p(d2)‖ − r."""

    drone: str
    other: str
    radius: float


@dataclass(frozen=True, slots=True)
class Compare:
    """`left op right` on real signals; robustness left − right (for > and >=) or
    right − left (for < and <=)."""

    op: CmpOp
    left: SExpr
    right: SExpr


@dataclass(frozen=True, slots=True)
class PayloadCmp:
    """Discrete: payload(drone) op value (a count of diverters on board)."""

    drone: str
    op: CmpOp
    value: float


class PlanEventKind(enum.Enum):
    """Discrete plan events at sample k, read from the payload signal between k and k + 1:
    INSTALL payload(k+1) = payload(k) − 1; REFILL payload(k+1) > payload(k);
    DONE t_k ≥ the drone's final landing (its last sortie is over)."""

    INSTALL = "install"
    REFILL = "refill"
    DONE = "done"


@dataclass(frozen=True, slots=True)
class PlanEvent:
    drone: str
    kind: PlanEventKind


@dataclass(frozen=True, slots=True)
class Const:
    """`true` (+inf) or `false` (−inf)."""

    value: bool


SpatialPredicate = InBox | OutBox | Distance | Compare
"""Predicates on the drones' positions and velocities: real margins (metres)."""
BooleanPredicate = PayloadCmp | PlanEvent | Const
"""Predicates on discrete data: robustness ±inf."""
Predicate = SpatialPredicate | BooleanPredicate

# ------------------------------------------------------------------------------- operators


@dataclass(frozen=True, slots=True)
class Interval:
    """[lo, hi] seconds after the time the enclosing operator is evaluated."""

    lo: float
    hi: float

    def __post_init__(self) -> None:
        if not 0.0 <= self.lo <= self.hi:
            raise ValueError(f"interval [{self.lo}, {self.hi}] must satisfy 0 <= lo <= hi")


@dataclass(frozen=True, slots=True)
class Not:
    child: StlFormula


@dataclass(frozen=True, slots=True)
class And:
    children: tuple[StlFormula, ...]

    def __post_init__(self) -> None:
        if not self.children:
            raise ValueError("And needs at least one child")


@dataclass(frozen=True, slots=True)
class Or:
    children: tuple[StlFormula, ...]

    def __post_init__(self) -> None:
        if not self.children:
            raise ValueError("Or needs at least one child")


@dataclass(frozen=True, slots=True)
class Always:
    interval: Interval
    child: StlFormula


@dataclass(frozen=True, slots=True)
class Eventually:
    interval: Interval
    child: StlFormula


@dataclass(frozen=True, slots=True)
class Until:
    """left until[a,b] right: some t' in t+[a,b] satisfies right and left holds on [t, t')."""

    interval: Interval
    left: StlFormula
    right: StlFormula


StlFormula = Predicate | Not | And | Or | Always | Eventually | Until

DISCRETE = (PayloadCmp, PlanEvent)


# --------------------------------------------------------------------------------- clauses


class ClauseKind(enum.Enum):
    WS = "ws"
    OBS = "obs"
    DIS = "dis"
    TR = "tr"
    RS = "rs"
    HM = "hm"
    REQ = "req"


@dataclass(frozen=True, slots=True)
class Clause:
    """One named requirement of φ, e.g. `ws[d1]`, `tr[s01_sw_03]`, `req[ceiling]`.

    `drone` / `peer` / `target` say which drone(s) and target it is about (None if many)."""

    name: str
    formula: StlFormula
    kind: ClauseKind
    drone: str | None = None
    target: str | None = None
    span: Span = NO_SPAN
    peer: str | None = None


@dataclass(frozen=True, slots=True)
class Spec:
    """φ = conjunction of the clauses (names unique), with the horizon it is evaluated on."""

    mission: str
    horizon: float
    clauses: tuple[Clause, ...]
    scheduled: bool = False

    def __post_init__(self) -> None:
        names = [c.name for c in self.clauses]
        if len(names) != len(set(names)):
            raise ValueError("clause names must be unique")

    def clause(self, name: str) -> Clause:
        return next(c for c in self.clauses if c.name == name)
