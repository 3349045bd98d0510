"""The MCAP log for Foxglove: scene, poses, GPS fixes, drone state, margins and events.

Input: Mission, Plan, Verdict, the fleet's dense samples and the built sorties. Output: the
bytes of `trajectory.mcap`, JSON messages with JSON Schemas:

- `/scene` (foxglove.SceneUpdate, t = 0): workspace edges, obstacles, towers, wires,
  targets, stations, homes and each sortie's autopilot path, with text labels;
- `/map` (foxglove.GeoJSON, t = 0): `map.geojson`, for the Map panel (the line, towers,
  stations, targets, workspace and the autopilot paths);
- `/drones/<d>/pose` (foxglove.PoseInFrame, frame `world`, every T_s), `/drones/<d>/location`
  (foxglove.LocationFix) and `/drones/<d>/state` (missionc.DroneState) every period T;
- `/robustness` (missionc.Robustness, every T): per `always` clause, the robustness of its
  body at that instant (the STL core's exact evaluator; see `margins.py`);
- `/events` (foxglove.Log): take-off, install, refill, landing, each clause's worst point and,
  in a replanned build, the event and what it changed (a warning at the event's time).

Log times are nanoseconds since the Unix epoch: t = 0 is `timing.start` (so the log lines up
with flight logs), or the epoch itself when the mission has none. Same input, same bytes:
LZ4 compression, fixed library string, canonical JSON, messages sorted by (time, topic), no
attachment index.
"""

from __future__ import annotations

import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from functools import cache
from typing import Any

import numpy as np
from mcap.writer import CompressionType, IndexType, Writer
from numpy.typing import NDArray

from missionc.canonical import canonical_json, e7_decimal, fmt_float
from missionc.emit.autopilot import FleetSamples, SortieBuild
from missionc.emit.geo import to_geodetic
from missionc.emit.geojson import write_geojson
from missionc.emit.map_features import map_features
from missionc.emit.margins import clause_margins
from missionc.emit.scene import FRAME, scene, stamp
from missionc.ir.mission import Mission, Obstacle
from missionc.ir.plan import Plan
from missionc.ir.stl import Spec
from missionc.ir.verdict import Verdict
from missionc.resources import SCHEMA_DIR
from missionc.stl.signals import payload_signal
from missionc.vehicle.clock import epoch_ns, samples_per_period

FloatArray = NDArray[np.float64]

LIBRARY = "missionc"

SCHEMAS = {
    "foxglove.GeoJSON": "foxglove/GeoJSON.json",
    "foxglove.SceneUpdate": "foxglove/SceneUpdate.json",
    "foxglove.PoseInFrame": "foxglove/PoseInFrame.json",
    "foxglove.LocationFix": "foxglove/LocationFix.json",
    "foxglove.Log": "foxglove/Log.json",
    "missionc.DroneState": "mcap/missionc.DroneState.schema.json",
    "missionc.Robustness": "mcap/missionc.Robustness.schema.json",
}

LOG_INFO = 2
LOG_WARNING = 3


@cache
def schema_document(name: str) -> dict[str, Any]:
    """The JSON Schema of a message type, with every `$ref` inlined (as Foxglove reads it)."""
    raw = json.loads((SCHEMA_DIR / SCHEMAS[name]).read_text(encoding="utf-8"))
    defs = raw.pop("$defs", {})

    def inline(node: Any) -> Any:
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str) and ref.startswith("#/$defs/"):
                return inline(defs[ref.split("/")[-1]])
            return {k: inline(v) for k, v in node.items()}
        if isinstance(node, list):
            return [inline(v) for v in node]
        return node

    out: dict[str, Any] = inline(raw)
    return out


def ns(t: float, t0: int = 0) -> int:
    """Log time of mission time t: nanoseconds after `t0` (`epoch_ns` of the mission)."""
    return t0 + round(t * 1e9)


def _yaw(vel: FloatArray) -> FloatArray:
    """Heading from the horizontal velocity, held while hovering (0 before the first move)."""
    speed = np.hypot(vel[:, 0], vel[:, 1])
    raw = np.arctan2(vel[:, 1], vel[:, 0])
    moving = speed > 0.2
    idx = np.where(moving, np.arange(len(raw)), -1)
    idx = np.maximum.accumulate(idx)
    out: FloatArray = np.where(idx >= 0, raw[np.maximum(idx, 0)], 0.0)
    return out


def pose_message(t_ns: int, p: FloatArray, yaw: float) -> dict[str, object]:
    """A foxglove.PoseInFrame at `p` heading `yaw` (rotation about the up axis)."""
    return {
        "timestamp": stamp(t_ns),
        "frame_id": FRAME,
        "pose": {
            "position": {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])},
            "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)},
        },
    }


def pose_bytes(t_ns: int, p: FloatArray, yaw: float) -> bytes:
    """`canonical_json(pose_message(...))`, written directly (there is one per sample)."""
    f = fmt_float
    sec, nsec = divmod(t_ns, 1_000_000_000)
    return (
        f'{{"frame_id":"{FRAME}","pose":{{"orientation":{{"w":{f(math.cos(yaw / 2))},'
        f'"x":0.0,"y":0.0,"z":{f(math.sin(yaw / 2))}}},"position":{{"x":{f(p[0])},'
        f'"y":{f(p[1])},"z":{f(p[2])}}}}},"timestamp":{{"nsec":{nsec},"sec":{sec}}}}}'
    ).encode()


def _phase_at(mission: Mission, plan: Plan, drone: str, t: float) -> tuple[str, int, str]:
    """(phase, sortie index or −1, current or next target) of a drone at time t."""
    plans = [p for p in plan.drones if p.drone == drone]
    if not plans:
        return "ground", -1, ""
    sorties = sorted(plans[0].sorties, key=lambda s: s.index)
    for i, s in enumerate(sorties):
        if s.takeoff <= t <= s.land:
            for v in s.visits:
                if v.start <= t <= v.end:
                    return "install", s.index, v.target
            nxt = next((v.target for v in s.visits if v.start > t), "")
            return "flight", s.index, nxt
        if i + 1 < len(sorties) and s.land < t < s.refill_end:
            return "refill", -1, ""
    return "ground", -1, ""


Message = tuple[int, str, bytes]
"""(log time in ns, topic, canonical JSON)."""


def _nearest_obstacles(
    obs: list[Obstacle], pos_c: Mapping[str, FloatArray]
) -> dict[str, tuple[FloatArray, NDArray[np.int64]] | None]:
    """Per drone, at the coarse samples: the distance to the nearest obstacle (its exact
    solid) and which."""
    solids = [o.solid for o in obs]
    rot = np.asarray([s.axes for s in solids], dtype=np.float64).reshape(-1, 3, 3)
    obs_lo = np.asarray([s.lo for s in solids], dtype=np.float64).reshape(-1, 3)
    obs_hi = np.asarray([s.hi for s in solids], dtype=np.float64).reshape(-1, 3)
    obs_near: dict[str, tuple[FloatArray, NDArray[np.int64]] | None] = {}
    for d, p in pos_c.items():
        if obs:
            q = np.einsum("oij,kj->koi", rot, p)  # [K, O, 3] in each solid's own axes
            outside = np.maximum(obs_lo[None] - q, q - obs_hi[None])  # [K, O, 3]
            dist = np.sqrt(np.sum(np.maximum(outside, 0.0) ** 2, axis=2))  # [K, O]
            obs_near[d] = (np.min(dist, axis=1), np.argmin(dist, axis=1))
        else:
            obs_near[d] = None
    return obs_near


def _pair_distances(pos_c: Mapping[str, FloatArray]) -> dict[str, tuple[FloatArray, list[str]]]:
    """Per drone, at the coarse samples: its distance to every other drone [O, K]."""
    names = sorted(pos_c)
    pair: dict[str, tuple[FloatArray, list[str]]] = {}
    for d in names:
        others = [o for o in names if o != d]
        if others:
            dists = np.stack([np.linalg.norm(pos_c[d] - pos_c[o], axis=1) for o in others])
            pair[d] = (dists, others)
    return pair


def _drone_messages(
    mission: Mission,
    plan: Plan,
    d: str,
    fleet: FleetSamples,
    coarse: NDArray[np.int64],
    obs: list[Obstacle],
    near: tuple[FloatArray, NDArray[np.int64]] | None,
    pr: tuple[FloatArray, list[str]] | None,
) -> list[Message]:
    """One drone's pose at every sample, its location and state at the coarse ones."""
    t = fleet.times
    t0 = epoch_ns(mission.timing)
    s = fleet.drones[d]
    yaw = _yaw(s.vel)
    topic = f"/drones/{d}/pose"
    msgs: list[Message] = []
    for k in range(len(t)):
        tn = ns(float(t[k]), t0)
        msgs.append((tn, topic, pose_bytes(tn, s.pos[k], float(yaw[k]))))
    lat, lon, alt = to_geodetic(mission.origin, s.pos[coarse])
    payload = payload_signal(mission, plan, d, t[coarse])
    speed = np.linalg.norm(s.vel[coarse], axis=1)
    for j, k in enumerate(coarse.tolist()):
        tk = float(t[k])
        tn = ns(tk, t0)
        fix = {
            "timestamp": stamp(tn),
            "frame_id": FRAME,
            "latitude": e7_decimal(int(lat[j])),
            "longitude": e7_decimal(int(lon[j])),
            "altitude": float(alt[j]),
            "position_covariance": [0.0] * 9,
            "position_covariance_type": 0,
        }
        msgs.append((tn, f"/drones/{d}/location", canonical_json(fix)))
        phase, sortie, target = _phase_at(mission, plan, d, tk)
        state = {
            "timestamp": stamp(tn),
            "drone": d,
            "phase": phase,
            "payload": int(payload[j]),
            "sortie": sortie,
            "target": target,
            "speed": float(speed[j]),
            "nearest_obstacle": obs[int(near[1][j])].name if near else "",
            "obstacle_distance": float(near[0][j]) if near else None,
            "nearest_drone": pr[1][int(np.argmin(pr[0][:, j]))] if pr else "",
            "drone_distance": float(np.min(pr[0][:, j])) if pr else None,
        }
        msgs.append((tn, f"/drones/{d}/state", canonical_json(state)))
    return msgs


def _robustness_messages(
    spec: Spec, mission: Mission, plan: Plan, fleet: FleetSamples, coarse: NDArray[np.int64]
) -> list[Message]:
    """The clauses' margins at the coarse samples, per clause, per kind and their minimum."""
    t = fleet.times
    t0 = epoch_ns(mission.timing)
    margins = clause_margins(spec, mission, plan, fleet, coarse.astype(np.int64))
    kinds = sorted({m.kind for m in margins})
    msgs: list[Message] = []
    for j, k in enumerate(coarse.tolist()):
        tn = ns(float(t[k]), t0)
        values = {m.field: _finite(float(m.values[j])) for m in margins}
        by_kind = {
            kind: _min_finite([float(m.values[j]) for m in margins if m.kind == kind])
            for kind in kinds
        }
        rob = {
            "timestamp": stamp(tn),
            "clauses": values,
            "kinds": by_kind,
            "margin": _min_finite([float(m.values[j]) for m in margins]),
        }
        msgs.append((tn, "/robustness", canonical_json(rob)))
    return msgs


def _messages(
    mission: Mission,
    plan: Plan,
    verdict: Verdict,
    spec: Spec,
    fleet: FleetSamples,
    builds: Mapping[tuple[str, int], SortieBuild],
) -> list[Message]:
    t = fleet.times
    stride = max(1, samples_per_period(mission.timing.period, mission.timing.sample_period))
    coarse = np.arange(0, len(t), stride)
    t0 = epoch_ns(mission.timing)
    features = map_features(mission, plan, builds)
    msgs: list[Message] = [
        (t0, "/scene", canonical_json(scene(mission, builds, t0))),
        (t0, "/map", canonical_json({"geojson": write_geojson(features, mission.name).decode()})),
    ]
    names = sorted(fleet.drones)
    obs = sorted(mission.obstacles, key=lambda o: o.name)
    pos_c = {d: fleet.drones[d].pos[coarse] for d in names}
    obs_near = _nearest_obstacles(obs, pos_c)
    pair = _pair_distances(pos_c)
    for d in names:
        msgs.extend(_drone_messages(mission, plan, d, fleet, coarse, obs, obs_near[d], pair.get(d)))
    msgs.extend(_robustness_messages(spec, mission, plan, fleet, coarse))
    msgs.extend(_events(mission, plan, verdict))
    return msgs


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _min_finite(xs: list[float]) -> float | None:
    finite = [x for x in xs if math.isfinite(x)]
    return min(finite) if finite else None


def _log(
    t: float, level: int, message: str, name: str, line: int, file: str, t0: int = 0
) -> tuple[int, str, bytes]:
    tn = ns(t, t0)
    doc = {
        "timestamp": stamp(tn),
        "level": level,
        "message": message,
        "name": name,
        "file": file,
        "line": line,
    }
    return tn, "/events", canonical_json(doc)


def _events(mission: Mission, plan: Plan, verdict: Verdict) -> list[tuple[int, str, bytes]]:
    src = os.path.basename(mission.source_file)
    t0 = epoch_ns(mission.timing)
    out: list[tuple[int, str, bytes]] = []
    for dp in sorted(plan.drones, key=lambda p: p.drone):
        d = dp.drone
        line = mission.drone(d).span.line
        sorties = sorted(dp.sorties, key=lambda s: s.index)
        for i, s in enumerate(sorties):
            out.append(
                _log(
                    s.takeoff,
                    LOG_INFO,
                    f"{d} takes off from {s.start_station} (sortie {s.index})",
                    d,
                    line,
                    src,
                    t0,
                )
            )
            for v in s.visits:
                tline = mission.target(v.target).span.line
                out.append(
                    _log(
                        v.end, LOG_INFO, f"{d} installs a diverter at {v.target}", d, tline, src, t0
                    )
                )
            out.append(_log(s.land, LOG_INFO, f"{d} lands at {s.end_station}", d, line, src, t0))
            if i + 1 < len(sorties):
                out.append(
                    _log(
                        s.land,
                        LOG_INFO,
                        f"{d} refills at {s.end_station} until t = {s.refill_end:g} s",
                        d,
                        line,
                        src,
                        t0,
                    )
                )
    for cl in verdict.clearances:
        out.append(
            _log(
                max(cl.time, 0.0),
                LOG_INFO,
                f"closest to a {cl.kind} obstacle: {cl.margin:.3f} m ({cl.drone}, {cl.obstacle})",
                "verify",
                0,
                src,
            )
        )
    for c in sorted(verdict.clauses, key=lambda c: c.name):
        who = f" ({c.drone})" if c.drone else ""
        if c.region and c.name.startswith("obs["):
            who += f", nearest obstacle {c.region}"
        level = LOG_INFO if c.robustness >= verdict.epsilon else LOG_WARNING
        rob = f"{c.robustness:.4f}" if math.isfinite(c.robustness) else str(c.robustness)
        t_worst = c.worst_time if math.isfinite(c.worst_time) else 0.0
        out.append(
            _log(
                max(t_worst, 0.0),
                level,
                f"clause {c.name}: worst robustness {rob} m here{who}",
                "verify",
                0,
                src,
                t0,
            )
        )
    return out


def write_mcap(
    mission: Mission,
    plan: Plan,
    verdict: Verdict,
    spec: Spec,
    fleet: FleetSamples,
    builds: Mapping[tuple[str, int], SortieBuild],
    *,
    tool_version: str,
    notes: Sequence[tuple[float, str]] = (),
    metadata: Mapping[str, str] | None = None,
) -> bytes:
    """The bytes of `trajectory.mcap`. `notes` (time, text) are logged on `/events` as
    warnings (a replan's event and what it changed); `metadata` becomes a `missionc.replan`
    metadata record."""
    msgs = _messages(mission, plan, verdict, spec, fleet, builds)
    src = os.path.basename(mission.source_file)
    t0 = epoch_ns(mission.timing)
    msgs.extend(_log(t, LOG_WARNING, text, "replan", 0, src, t0) for t, text in notes)
    msgs.sort()
    topics: dict[str, str] = {
        "/scene": "foxglove.SceneUpdate",
        "/map": "foxglove.GeoJSON",
        "/robustness": "missionc.Robustness",
    }
    topics["/events"] = "foxglove.Log"
    for d in sorted(fleet.drones):
        topics[f"/drones/{d}/pose"] = "foxglove.PoseInFrame"
        topics[f"/drones/{d}/location"] = "foxglove.LocationFix"
        topics[f"/drones/{d}/state"] = "missionc.DroneState"
    buf = io.BytesIO()
    writer = Writer(
        buf,
        compression=CompressionType.LZ4,
        index_types=IndexType.CHUNK | IndexType.MESSAGE | IndexType.METADATA,
    )
    writer.start(profile="", library=LIBRARY)
    schema_ids = {
        name: writer.register_schema(name, "jsonschema", canonical_json(schema_document(name)))
        for name in sorted(set(topics.values()))
    }
    channels = {
        topic: writer.register_channel(topic, "json", schema_ids[topics[topic]])
        for topic in sorted(topics)
    }
    seq = dict.fromkeys(channels, 0)
    for tn, topic, data in msgs:
        writer.add_message(
            channels[topic], log_time=tn, data=data, publish_time=tn, sequence=seq[topic]
        )
        seq[topic] += 1
    writer.add_metadata(
        "missionc",
        {
            "mission": mission.name,
            "source_sha256": mission.source_sha256,
            "tool_version": tool_version,
            "clock": "mission time; t = 0 at "
            + (mission.timing.start or "the epoch (the mission has no timing.start)"),
        },
    )
    if metadata:
        writer.add_metadata("missionc.replan", dict(sorted(metadata.items())))
    writer.finish()  # type: ignore[no-untyped-call]
    return buf.getvalue()
