"""The state of the fleet at an instant, reconstructed from a built plan and trajectory.

Input: Mission, Plan, Trajectory and a time t on the mission clock. Output: per drone a
`DroneState`: position and velocity at t (the quintic primitives sampled exactly), the
diverters on board, the targets installed by t (visits that ended by t), the sortie in
flight (or None on the ground) and when and where the drone can next take off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from missionc.ir.mission import Mission, Vec3
from missionc.ir.plan import Plan, Sortie
from missionc.ir.trajectory import DroneTrajectory, Trajectory
from missionc.vehicle.clock import ceil_to_period, nearest_index
from missionc.vehicle.primitives import sample


@dataclass(frozen=True, slots=True)
class DroneState:
    """One drone at time `time`. `sortie` is the index of the sortie in flight (take-off ≤ t <
    landing) or None; `station` is where the drone is (or lands next) when on the ground or
    in flight; `free_at` is the earliest time it could take off for a new sortie after its
    plan (last landing + refill; t for a drone that never flew)."""

    drone: str
    time: float
    position: Vec3
    velocity: Vec3
    payload: int
    installed: tuple[str, ...]
    sortie: int | None
    station: str
    free_at: float
    finished: bool


def position_at(traj: DroneTrajectory, period: float, sample_period: float, t: float) -> Vec3:
    """Position of the primitive path at t (the nearest dense sample)."""
    times, p, _, _ = sample(traj, period, sample_period)
    k = int(np.clip(nearest_index(t, sample_period), 0, len(times) - 1))
    return (float(p[k, 0]), float(p[k, 1]), float(p[k, 2]))


def _velocity_at(traj: DroneTrajectory, period: float, sample_period: float, t: float) -> Vec3:
    times, _, v, _ = sample(traj, period, sample_period)
    k = int(np.clip(nearest_index(t, sample_period), 0, len(times) - 1))
    return (float(v[k, 0]), float(v[k, 1]), float(v[k, 2]))


def _in_flight(sorties: tuple[Sortie, ...], t: float) -> Sortie | None:
    for s in sorties:
        if s.takeoff < t < s.land:
            return s
    return None


def drone_state(
    mission: Mission, plan: Plan, trajectory: Trajectory, drone: str, t: float
) -> DroneState:
    """The state of one drone at t (see the module docstring)."""
    timing = mission.timing
    d = mission.drone(drone)
    sorties = plan.drone_plan(drone).sorties if any(p.drone == drone for p in plan.drones) else ()
    traj = trajectory.drone(drone)
    pos = position_at(traj, timing.period, timing.sample_period, t)
    vel = _velocity_at(traj, timing.period, timing.sample_period, t)
    installed = tuple(v.target for s in sorties for v in s.visits if v.end <= t)
    flying = _in_flight(sorties, t)
    payload = d.capacity
    station = d.start
    for s in sorties:
        if s.takeoff < t:
            station = s.end_station
            payload = d.capacity - sum(1 for v in s.visits if v.end <= t)
            if t > s.refill_end and s is not sorties[-1]:
                payload = d.capacity
    finished = bool(sorties) and t >= sorties[-1].land
    if sorties:
        free_at = ceil_to_period(sorties[-1].land + timing.t_refill, timing.period)
    else:
        free_at = ceil_to_period(t, timing.period)
    return DroneState(
        drone=drone,
        time=t,
        position=pos,
        velocity=vel,
        payload=payload,
        installed=installed,
        sortie=flying.index if flying is not None else None,
        station=station,
        free_at=max(free_at, ceil_to_period(t, timing.period)),
        finished=finished,
    )


def fleet_state(
    mission: Mission, plan: Plan, trajectory: Trajectory, t: float
) -> dict[str, DroneState]:
    """The state of every drone of the mission at t (mission order)."""
    return {d.name: drone_state(mission, plan, trajectory, d.name, t) for d in mission.drones}
