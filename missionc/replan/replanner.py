"""replan(): from a built plan and trajectory and one event to a new verified build.

Input: Mission, Plan, Trajectory (a verified build) and an Event. Output: a `ReplanResult`:
the mission after the event, a Plan over the whole horizon on the same clock (the past
unchanged, unaffected drones keep their sorties, the left-over targets appended as new
sorties of the drones that take them), a Trajectory whose prefix up to the event is the
original one, its Verdict and a structured diff. Raises MissionError: MC601 when the fleet
cannot absorb the event within the horizon (with the best partial plan), MC602/MC604 (the
event kind's handler, `replan.handlers`), MC4xx when the new trajectory does not verify.

Trajectory: the drones whose plan changed are re-solved after their pin (the failed drone
after the event; a drone given new sorties after the moment it is ready), the others held at
their original trajectory; if that misses ε, every drone is re-solved from the event on.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Collection
from dataclasses import dataclass

from missionc.diagnostics import Diagnostic, MissionError
from missionc.ir.events import Event
from missionc.ir.mission import Mission
from missionc.ir.plan import Plan, Sortie
from missionc.ir.trajectory import Trajectory
from missionc.ir.verdict import Verdict
from missionc.replan.applied import Applied
from missionc.replan.handlers import apply_event, handler_for
from missionc.replan.merge import replanned_mission
from missionc.replan.reassign import Reassignment, reassign, without_stations
from missionc.replan.repool import repool
from missionc.trajectory.settings import TrajectorySettings
from missionc.vehicle.clock import nearest_index


@dataclass(frozen=True, slots=True)
class ReplanDiff:
    """What changed: (target, from drone, to drone); cancelled and added sorties (drone,
    index); retimed sorties (drone, index, old landing, new landing); drones untouched."""

    reassigned: tuple[tuple[str, str, str], ...]
    cancelled: tuple[tuple[str, int], ...]
    added: tuple[tuple[str, int], ...]
    retimed: tuple[tuple[str, int, float, float], ...]
    unchanged: tuple[str, ...]

    def to_json(self) -> dict[str, object]:
        return {
            "reassigned": [{"target": q, "from": a, "to": b} for q, a, b in self.reassigned],
            "cancelled": [{"drone": d, "sortie": i} for d, i in self.cancelled],
            "added": [{"drone": d, "sortie": i} for d, i in self.added],
            "retimed": [
                {"drone": d, "sortie": i, "land_was": a, "land": b} for d, i, a, b in self.retimed
            ],
            "unchanged": list(self.unchanged),
        }


@dataclass(frozen=True, slots=True)
class ReplanResult:
    """The replanned build (see the module docstring); `seconds` per phase."""

    event: Event
    time: float
    mission: Mission
    plan: Plan
    trajectory: Trajectory
    verdict: Verdict
    diff: ReplanDiff
    applied: Applied
    reassignment: Reassignment
    seconds: dict[str, float]
    lost: tuple[str, ...] = ()
    """Drones lost so far (this event's and the `unavailable` ones given to `replan`)."""

    def summary(self) -> str:
        """A few lines for the terminal: the event, what changed, the new verdict."""
        e, d = self.event, self.diff
        lines = [f"event `{e.name}` ({e.kind}) at {self.time:g} s"]
        if d.reassigned:
            moves = ", ".join(f"{q} {a}->{b}" for q, a, b in d.reassigned)
            lines.append(f"  reassigned: {moves}")
        for label, items in (("cancelled", d.cancelled), ("added", d.added)):
            if items:
                lines.append(f"  {label}: " + ", ".join(f"{x}#{i}" for x, i in items))
        if d.retimed:
            lines.append(
                "  retimed: "
                + ", ".join(f"{x}#{i} lands {a:g}->{b:g} s" for x, i, a, b in d.retimed)
            )
        lines.append(f"  unchanged: {', '.join(d.unchanged) or '-'}")
        v = self.verdict
        state = "verified" if v.satisfied else "NOT verified"
        lines.append(
            f"  {state}, robustness {v.robustness:.3f} m >= epsilon {v.epsilon:g} m; "
            f"makespan {self.plan.makespan:g} s"
        )
        return "\n".join(lines) + "\n"


def absorb(
    mission: Mission,
    trajectory: Trajectory,
    applied: Applied,
    *,
    reserve_delay: float | None = None,
    time_limit: float = 10.0,
    partial: bool = True,
    wide: bool = True,
    unavailable: Collection[str] = (),
) -> tuple[Applied, Reassignment]:
    """Reassign the left-over targets: first with every other drone's plan kept (new sorties
    after its last landing); when that cannot place them all, with every sortie that takes
    off at or after the event pooled too (`repool`). With `partial`, an incomplete answer
    holds the best partial plan found (fewest targets unplaced). Without `wide`, only the
    first step is tried. Drones in `unavailable` (lost in an earlier event) take no work;
    new sorties use no station the event closed."""

    def usable(a: Applied) -> Applied:
        keep = tuple(c for c in a.candidates if c.drone not in unavailable)
        return a if keep == a.candidates else dataclasses.replace(a, candidates=keep)

    delay = mission.timing.t_refill if reserve_delay is None else reserve_delay
    applied = usable(applied)
    open_mission = without_stations(mission, applied.closed)
    new = reassign(
        open_mission, applied.targets, applied.candidates, time_limit=time_limit, partial=False
    )
    if new.complete:
        return applied, new
    pooled = usable(repool(mission, trajectory, applied, delay)) if wide else applied
    broad: Reassignment | None = None
    if pooled is not applied:
        broad = reassign(
            open_mission,
            pooled.targets,
            pooled.candidates,
            time_limit=time_limit,
            partial=partial,
        )
        if broad.complete:
            return pooled, broad
    if not partial:
        return applied, new
    narrow = reassign(open_mission, applied.targets, applied.candidates, time_limit=time_limit)
    if broad is not None and len(broad.unplaced) < len(narrow.unplaced):
        return pooled, broad
    return applied, narrow


def _same(a: Sortie, b: Sortie) -> bool:
    """Equal but for the refill (which does not move the drone: it stays in the station)."""
    return (a.takeoff, a.land, a.visits, a.start_station, a.end_station) == (
        b.takeoff,
        b.land,
        b.visits,
        b.start_station,
        b.end_station,
    )


def _pins(old: Plan, new: Plan, t: float, k0: int, period: float) -> dict[str, int]:
    """Per drone whose plan changed, the last waypoint its trajectory keeps: the waypoint
    before its first changed sortie takes off, and at most the event's."""
    before = {p.drone: p.sorties for p in old.drones}
    pins: dict[str, int] = {}
    for p in new.drones:
        was = before.get(p.drone, ())
        first: float | None = None
        for i in range(max(len(was), len(p.sorties))):
            a = was[i] if i < len(was) else None
            b = p.sorties[i] if i < len(p.sorties) else None
            if a is not None and b is not None and _same(a, b):
                continue
            first = min(x.takeoff for x in (a, b) if x is not None)
            break
        if first is None:
            continue
        pins[p.drone] = max(k0, nearest_index(first, period) - 1) if first >= t else k0
    return pins


def _mc601(applied: Applied, new: Reassignment) -> MissionError:
    e = applied.event
    n_left = len(new.unplaced)
    msg = (
        f"event `{e.name}`: the fleet cannot absorb the event within the horizon of "
        f"{applied.mission.timing.horizon:g} s: {n_left} of {len(applied.targets)} "
        "left-over targets remain"
    )
    notes = [
        f"best partial plan: {len(new.placed)} targets placed"
        + (f", finishing at {new.finish:g} s" if new.placed else ""),
        "targets that remain: " + ", ".join(new.unplaced),
        "drones available: "
        + (
            ", ".join(f"{c.drone} (ready {c.ready:g} s at {c.station})" for c in applied.candidates)
            or "none"
        ),
    ]
    return MissionError(
        [
            Diagnostic(
                "MC601",
                msg,
                e.span,
                hint="add a reserve drone, raise timing.horizon, or accept the partial plan",
                notes=tuple(notes),
            )
        ]
    )


def replan(
    mission: Mission,
    plan: Plan,
    trajectory: Trajectory,
    event: Event,
    *,
    reserve_delay: float | None = None,
    assign_time_limit: float = 10.0,
    settings: TrajectorySettings | None = None,
    verify: bool = True,
    unavailable: Collection[str] = (),
    closed: Collection[str] = (),
) -> ReplanResult:
    """The replanned, verified build after `event` (see the module docstring).
    `reserve_delay` (s, default T_rs): launch delay of a drone waiting on the ground;
    `unavailable`: drones that take no new work (to replan a replanned build, pass the
    drones lost before: `ReplanResult.lost`); `closed`: stations no new sortie may use and
    where a drone on the ground takes no more work (closed, or a landing site, before)."""
    t0 = time.perf_counter()
    applied = apply_event(mission, plan, trajectory, event, reserve_delay=reserve_delay)
    if closed:
        shut = tuple(sorted(set(applied.closed) | set(closed)))
        applied = dataclasses.replace(
            applied,
            closed=shut,
            candidates=tuple(c for c in applied.candidates if c.station not in shut),
        )
    applied, new = absorb(
        mission,
        trajectory,
        applied,
        reserve_delay=reserve_delay,
        time_limit=assign_time_limit,
        unavailable=unavailable,
    )
    seconds = time.perf_counter() - t0
    if not new.complete:
        raise _mc601(applied, new)
    return complete_replan(
        plan,
        trajectory,
        applied,
        new,
        settings=settings,
        verify=verify,
        unavailable=unavailable,
        assign_seconds=seconds,
    )


def _diff(
    mission: Mission, applied: Applied, new: Reassignment, merged: Plan, changed: Collection[str]
) -> ReplanDiff:
    """What the replan changed: the targets that moved, the sorties cancelled, added and
    retimed, and the drones whose trajectory is the original one (not in `changed`)."""
    added = tuple(
        (p.drone, s.index)
        for p in merged.drones
        for s in p.sorties
        if any(s.takeoff == x.takeoff for x in new.of(p.drone))
    )
    to = {v.target: name for name, extra in new.sorties for s in extra for v in s.visits}
    return ReplanDiff(
        reassigned=tuple((q, a, to[q]) for q, a in applied.origin if to[q] != a),
        cancelled=applied.cancelled,
        added=added,
        retimed=applied.retimed,
        unchanged=tuple(d.name for d in mission.drones if d.name not in changed),
    )


def _reoptimised(
    mission: Mission,
    merged: Plan,
    plan: Plan,
    trajectory: Trajectory,
    applied: Applied,
    settings: TrajectorySettings | None,
) -> tuple[Trajectory, dict[str, int]]:
    """The trajectory of the merged plan, the changed drones re-solved after their pins
    (every drone from the event on, if that misses ε), and those pins."""
    from missionc.trajectory.prefix import optimise_with_prefix

    period = mission.timing.period
    k0 = nearest_index(applied.t_pin, period)
    pins = _pins(plan, merged, applied.time, k0, period)
    moving = set(pins) | {p.drone for p in merged.drones if p.sorties}
    fallback = {d: k0 for d in sorted(moving)}
    traj = optimise_with_prefix(
        mission, merged, trajectory, pins, fallback_pin=fallback, settings=settings
    )
    return traj, pins


def complete_replan(
    plan: Plan,
    trajectory: Trajectory,
    applied: Applied,
    new: Reassignment,
    *,
    settings: TrajectorySettings | None = None,
    verify: bool = True,
    unavailable: Collection[str] = (),
    assign_seconds: float = 0.0,
) -> ReplanResult:
    """The rest of `replan` once the event is applied and its targets reassigned (`new`
    complete): merge (the event kind's handler), re-optimise the changed drones after their
    pins, verify."""
    from missionc.verify import require_verified
    from missionc.verify import verify as run_verify

    t0 = time.perf_counter() - assign_seconds
    secs: dict[str, float] = {"assign": assign_seconds}
    plan2 = handler_for(applied.event).merge(applied.mission, applied, new, plan)
    m2 = replanned_mission(applied, plan2)
    t1 = time.perf_counter()
    traj2, pins = _reoptimised(m2, plan2, plan, trajectory, applied, settings)
    secs["optimise"] = time.perf_counter() - t1
    t2 = time.perf_counter()
    verdict = (require_verified if verify else run_verify)(m2, plan2, traj2)
    secs["verify"] = time.perf_counter() - t2
    diff = _diff(m2, applied, new, plan2, set(pins))
    secs["total"] = time.perf_counter() - t0
    lost = set(unavailable) | ({applied.failed} if applied.failed else set())
    return ReplanResult(
        applied.event,
        applied.time,
        m2,
        plan2,
        traj2,
        verdict,
        diff,
        applied,
        new,
        secs,
        tuple(sorted(lost)),
    )
