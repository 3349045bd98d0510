"""Mission IR: the resolved, checked mission. Output of `missionc.check.resolve`, input of every
later stage. All quantities are SI (m, s, m/s, m/s²) in the local east-north-up frame whose
origin is `Mission.origin`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from missionc.ir.events import Event
from missionc.ir.formula import Formula
from missionc.ir.solid import OrientedBox as OrientedBox
from missionc.ir.solid import Vec3 as Vec3
from missionc.ir.span import NO_SPAN, Span


@dataclass(frozen=True, slots=True)
class Box:
    """Axis-aligned box [lo, hi] (closed)."""

    lo: Vec3
    hi: Vec3

    def __post_init__(self) -> None:
        if len(self.lo) != 3 or len(self.hi) != 3:
            raise ValueError("a box has three coordinates per corner")
        if any(a > b for a, b in zip(self.lo, self.hi, strict=True)):
            raise ValueError(f"box min {self.lo} exceeds max {self.hi}")

    @property
    def center(self) -> Vec3:
        return (
            (self.lo[0] + self.hi[0]) / 2,
            (self.lo[1] + self.hi[1]) / 2,
            (self.lo[2] + self.hi[2]) / 2,
        )

    @property
    def size(self) -> Vec3:
        return (self.hi[0] - self.lo[0], self.hi[1] - self.lo[1], self.hi[2] - self.lo[2])

    def contains(self, p: Vec3) -> bool:
        return all(lo <= x <= hi for lo, x, hi in zip(self.lo, p, self.hi, strict=True))

    def inside(self, other: Box) -> bool:
        """True when this box lies entirely within `other`."""
        return all(o <= a for o, a in zip(other.lo, self.lo, strict=True)) and all(
            a <= o for o, a in zip(other.hi, self.hi, strict=True)
        )

    def intersects(self, other: Box) -> bool:
        """True when the open interiors overlap (touching faces do not count)."""
        return all(
            a_lo < b_hi and b_lo < a_hi
            for a_lo, a_hi, b_lo, b_hi in zip(self.lo, self.hi, other.lo, other.hi, strict=True)
        )


class ObstacleKind(enum.Enum):
    BOX = "box"
    TOWER = "tower"
    WIRE = "wire"
    """A piece of shield wire."""
    CONDUCTOR = "conductor"
    """A piece of phase conductor (energised: its own clearance)."""
    CROSSARM = "crossarm"
    """A tower's cross-arm with the insulator string below it."""
    GROUND = "ground"
    """The ground under a span, where it stands above the workspace's floor."""


BOUNDS_TOLERANCE = 1e-6
"""m: how far an obstacle's shape may stick out of its `box` (rounded coordinates)."""


@dataclass(frozen=True, slots=True)
class Obstacle:
    """A region no drone may enter. `shape` is the exact solid when the obstacle is turned
    (a wire piece, a tower, a cross-arm, the ground under a span); `box` is then its
    axis-aligned bounding box, which what only needs a conservative outline reads (the
    assignment's leg shapes, landing sites, pictures). Without `shape` the box is exact."""

    name: str
    box: Box
    kind: ObstacleKind = ObstacleKind.BOX
    span: Span = NO_SPAN
    shape: OrientedBox | None = None

    def __post_init__(self) -> None:
        if self.shape is not None:
            lo, hi = self.shape.bounds()
            tol = BOUNDS_TOLERANCE
            if any(b < a - tol for a, b in zip(self.box.lo, lo, strict=True)) or any(
                b > a + tol for a, b in zip(self.box.hi, hi, strict=True)
            ):
                raise ValueError(f"the box of obstacle {self.name} does not bound its shape")

    @property
    def solid(self) -> OrientedBox:
        """The exact solid: `shape`, or the box as an oriented box."""
        return self.shape or OrientedBox.axis_aligned(self.box.lo, self.box.hi)


@dataclass(frozen=True, slots=True)
class Station:
    """A refilling station: drones take off, land, refill and end their day in its box."""

    name: str
    box: Box
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class Home:
    """A home region: once a drone has entered it, it stays (paper's hm clause)."""

    name: str
    box: Box
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class Target:
    """A region the drone must hold for T_ins to install one diverter.

    `wire_point` is the point on the wire the diverter clips on (None for explicit targets);
    `line_index` orders generated targets along the line (span, wire, position)."""

    name: str
    box: Box
    span: Span = NO_SPAN
    wire_point: Vec3 | None = None
    line_index: int | None = None


class DroneRole(enum.Enum):
    ACTIVE = "active"
    RESERVE = "reserve"


@dataclass(frozen=True, slots=True)
class Drone:
    """A multirotor. `start` and `home` name a station and a home region (or station);
    `pad` is where it stands at t = 0 (inside the start station; its centre by default).
    `available_from` (s, mission clock) is the earliest time of its first take-off; the
    assignment rounds it up to a multiple of the period."""

    name: str
    start: str
    home: str
    capacity: int
    v_max: Vec3
    a_max: Vec3
    pad: Vec3
    role: DroneRole = DroneRole.ACTIVE
    span: Span = NO_SPAN
    available_from: float = 0.0

    def __post_init__(self) -> None:
        if self.capacity < 1:
            raise ValueError("capacity must be at least 1")
        if self.available_from < 0:
            raise ValueError("available_from must not be negative")
        if min(self.v_max) <= 0 or min(self.a_max) <= 0:
            raise ValueError("velocity and acceleration limits must be positive")


@dataclass(frozen=True, slots=True)
class Timing:
    """horizon T_N, install dwell T_ins, refill dwell T_rs, primitive period T, sample T_s;
    `start`: the wall-clock time of t = 0 (ISO 8601 with its UTC offset), or None."""

    horizon: float
    t_install: float
    t_refill: float
    period: float = 1.0
    sample_period: float = 0.05
    start: str | None = None

    def __post_init__(self) -> None:
        if min(self.horizon, self.period, self.sample_period) <= 0:
            raise ValueError("horizon and periods must be positive")
        if min(self.t_install, self.t_refill) < 0:
            raise ValueError("dwell times must not be negative")


@dataclass(frozen=True, slots=True)
class Safety:
    """separation Γ_dis between drones and the robustness margin ε."""

    separation: float
    epsilon: float


class ObjectiveKind(enum.Enum):
    DISTANCE = "distance"
    MAKESPAN = "makespan"


class Formulation(enum.Enum):
    """Trajectory objective: exact epigraph (max ρ s.t. ρ ≤ margins) or smooth (paper)."""

    EPIGRAPH = "epigraph"
    SMOOTH = "smooth"


@dataclass(frozen=True, slots=True)
class Objective:
    kind: ObjectiveKind = ObjectiveKind.MAKESPAN
    balance: float | None = None
    energy_weight: float = 0.0


@dataclass(frozen=True, slots=True)
class Smoothing:
    """Smoothing constants C of the log-sum-exp robustness (STL terms, separation terms)."""

    stl: float = 10.0
    separation: float = 5.0


@dataclass(frozen=True, slots=True)
class SolverOptions:
    assign_time_limit: float = 60.0
    assign_gap: float = 1e-4
    nlp_max_iter: int = 3000
    nlp_tol: float = 1e-6
    formulation: Formulation = Formulation.EPIGRAPH


@dataclass(frozen=True, slots=True)
class Requirement:
    """An extra STL requirement written by the user; `formula` is the parsed AST."""

    name: str
    text: str
    formula: Formula
    span: Span = NO_SPAN


class Firmware(enum.Enum):
    ARDUPILOT = "ardupilot"
    PX4 = "px4"


class AltitudeMode(enum.Enum):
    RELATIVE = "relative"
    AMSL = "amsl"


@dataclass(frozen=True, slots=True)
class Export:
    firmware: Firmware = Firmware.ARDUPILOT
    altitude_mode: AltitudeMode = AltitudeMode.RELATIVE
    cruise_speed: float = 2.0
    nav_delay: bool = True
    path_tolerance: float = 0.25


@dataclass(frozen=True, slots=True)
class Origin:
    """Geodetic origin of the local ENU frame: degrees and metres above mean sea level."""

    lat: float
    lon: float
    alt: float


@dataclass(frozen=True, slots=True)
class Tower:
    name: str
    base: Vec3
    height: float
    footprint: tuple[float, float]
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class Wire:
    """A wire of one span, sampled as a polyline (for pictures): a shield wire, or a phase
    conductor when `phase` (energised, no diverters on it)."""

    name: str
    points: tuple[Vec3, ...]
    phase: bool = False


@dataclass(frozen=True, slots=True)
class PowerLine:
    """What the `powerline` section described, kept for emission (scene pictures)."""

    towers: tuple[Tower, ...]
    wires: tuple[Wire, ...]


@dataclass(frozen=True, slots=True)
class InputFile:
    """A file the mission file names and the loader read (a tower CSV): its path as the
    mission file writes it (relative to the mission file's folder) and its bytes' SHA-256."""

    path: str
    sha256: str


@dataclass(frozen=True, slots=True)
class Mission:
    """The whole checked mission. Name-keyed lookups via the helper methods."""

    name: str
    source_file: str
    source_sha256: str
    origin: Origin
    workspace: Box
    obstacles: tuple[Obstacle, ...]
    stations: tuple[Station, ...]
    homes: tuple[Home, ...]
    targets: tuple[Target, ...]
    drones: tuple[Drone, ...]
    timing: Timing
    safety: Safety
    objective: Objective = Objective()
    smoothing: Smoothing = Smoothing()
    solver: SolverOptions = SolverOptions()
    requirements: tuple[Requirement, ...] = ()
    events: tuple[Event, ...] = ()
    export: Export = Export()
    powerline: PowerLine | None = None
    description: str = ""
    span: Span = NO_SPAN
    inputs: tuple[InputFile, ...] = ()
    """The other files the mission was read from (a tower CSV), in the order read."""

    def station(self, name: str) -> Station:
        return next(s for s in self.stations if s.name == name)

    def target(self, name: str) -> Target:
        return next(t for t in self.targets if t.name == name)

    def drone(self, name: str) -> Drone:
        return next(d for d in self.drones if d.name == name)

    def home_box(self, drone: Drone) -> Box:
        """The box of a drone's home: a home region or, by default, a station."""
        for h in self.homes:
            if h.name == drone.home:
                return h.box
        return self.station(drone.home).box

    def region_box(self, name: str) -> Box | None:
        """The box of any named region (station, home, target, obstacle), or None."""
        for group in (self.stations, self.homes, self.targets, self.obstacles):
            for r in group:
                if r.name == name:
                    return r.box
        return None

    @property
    def active_drones(self) -> tuple[Drone, ...]:
        return tuple(d for d in self.drones if d.role is DroneRole.ACTIVE)
