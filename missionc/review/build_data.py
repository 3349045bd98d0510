"""A build read back from its data files.

Input: the files of a build (see `build_files`). Output: `BuildData`: the manifest as
parsed JSON, the Plan IR and the Trajectory IR from `state/` (read by
`missionc.statefiles.read`, so exactly what the build had in memory), the scene of the line
from the `/scene` message of `trajectory.mcap`, the events it replans or was replanned for,
and the dense flight of every drone sampled by the project's motion primitives. Nothing is
solved again. A folder that is not a build raises `MissionError` (MC607) naming what is
missing or broken.
"""

from __future__ import annotations

import io
import json
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from missionc.diagnostics import Diagnostic, MissionError
from missionc.emit.scene import quaternion_matrix
from missionc.ir.plan import Plan
from missionc.ir.trajectory import Trajectory
from missionc.review.build_files import SubFiles, sub_builds
from missionc.statefiles.read import plan_from_data, trajectory_from_data
from missionc.statefiles.write import STATE_PLAN, STATE_TRAJECTORY

FloatArray = NDArray[np.float64]

MANIFEST = "manifest.json"
MCAP_LOG = "trajectory.mcap"


def not_a_build(where: str, problem: str) -> MissionError:
    return MissionError(
        [
            Diagnostic(
                "MC607",
                f"{where}: {problem}",
                None,
                "give the folder `missionc build` wrote for one mission (e.g. build/<mission>)",
            )
        ]
    )


@dataclass(frozen=True, slots=True)
class Box2:
    """An axis-aligned box of the scene: lower and upper corner (east, north, up); for a
    turned cube its bounding box, and `outline` the cube's outline seen from above (the
    convex hull of its corners, east/north)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    outline: tuple[tuple[float, float], ...] = ()


@dataclass(frozen=True, slots=True)
class Scene:
    """The static scene of the mission, as the MCAP log's `/scene` carries it."""

    workspace: Box2 | None
    towers: tuple[tuple[str, Box2], ...]
    wires: tuple[tuple[str, FloatArray], ...]
    targets: tuple[tuple[str, Box2], ...]
    stations: tuple[tuple[str, Box2], ...]
    homes: tuple[tuple[str, Box2], ...]
    obstacles: tuple[tuple[str, Box2], ...]
    """Obstacles that are not towers: wire keep-clear boxes and the mission's own boxes."""


@dataclass(frozen=True, slots=True)
class EventMark:
    """An event on the mission clock: its name, kind and time (s)."""

    name: str
    kind: str
    time: float


def _json(files: Mapping[str, bytes], rel: str, where: str) -> Any:
    if rel not in files:
        raise not_a_build(where, f"no `{rel}`")
    try:
        return json.loads(files[rel])
    except ValueError as exc:
        raise not_a_build(where, f"`{rel}` is not JSON ({exc})") from None


def _hull(pts: FloatArray) -> tuple[tuple[float, float], ...]:
    """Convex hull of 2-D points, counter-clockwise (monotone chain)."""
    ps = sorted({(round(float(x), 9), round(float(y), 9)) for x, y in pts})

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while (
                len(out) >= 2
                and (
                    (out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                    - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])
                )
                <= 0
            ):
                out.pop()
            out.append(p)
        return out

    lower, upper = half(ps), half(ps[::-1])
    return tuple(lower[:-1] + upper[:-1])


def _cube_box(cube: Mapping[str, Any]) -> Box2:
    """The axis-aligned outline of a cube (of a turned cube: its bounding box and its
    outline from above)."""
    c, s = cube["pose"]["position"], cube["size"]
    q = cube["pose"]["orientation"]
    m = np.asarray(quaternion_matrix(q), dtype=np.float64)
    size = np.asarray([s["x"], s["y"], s["z"]], dtype=np.float64)
    half = np.abs(m) @ size / 2
    lo = (float(c["x"] - half[0]), float(c["y"] - half[1]), float(c["z"] - half[2]))
    hi = (float(c["x"] + half[0]), float(c["y"] + half[1]), float(c["z"] + half[2]))
    if q["w"] == 1.0:
        return Box2(lo, hi)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = np.asarray([c["x"], c["y"], c["z"]]) + (signs * size / 2) @ m.T
    return Box2(lo, hi, _hull(corners[:, :2]))


def _points(line: Mapping[str, Any]) -> FloatArray:
    return np.asarray([[p["x"], p["y"], p["z"]] for p in line["points"]], dtype=np.float64)


def scene_from_update(update: Mapping[str, Any]) -> Scene:
    """The scene of a foxglove.SceneUpdate written by `missionc.emit.scene`."""
    groups: dict[str, list[tuple[str, Any]]] = {}
    for ent in update.get("entities", []):
        kind, _, name = str(ent["id"]).partition("/")
        groups.setdefault(kind, []).append((name, ent))

    def boxes(kind: str) -> tuple[tuple[str, Box2], ...]:
        return tuple(
            sorted((n, _cube_box(e["cubes"][0])) for n, e in groups.get(kind, []) if e["cubes"])
        )

    workspace = None
    for _, ent in groups.get("workspace", []):
        pts = _points(ent["lines"][0])
        workspace = Box2(
            (float(pts[:, 0].min()), float(pts[:, 1].min()), float(pts[:, 2].min())),
            (float(pts[:, 0].max()), float(pts[:, 1].max()), float(pts[:, 2].max())),
        )
    towers = boxes("tower")
    tower_names = {n for n, _ in towers}
    return Scene(
        workspace=workspace,
        towers=towers,
        wires=tuple(sorted((n, _points(e["lines"][0])) for n, e in groups.get("wire", []))),
        targets=boxes("target"),
        stations=boxes("station"),
        homes=boxes("home"),
        obstacles=tuple((n, b) for n, b in boxes("obstacle") if n not in tower_names),
    )


def read_scene(mcap: bytes) -> Scene:
    """The `/scene` of an MCAP log (only its chunk is decompressed)."""
    from mcap.reader import make_reader

    reader = make_reader(io.BytesIO(mcap))
    for _schema, _channel, message in reader.iter_messages(topics=["/scene"]):
        return scene_from_update(json.loads(message.data))
    return Scene(None, (), (), (), (), (), ())


@dataclass(frozen=True)
class BuildData:
    """One build read from its files (`where` names it in messages)."""

    where: str
    files: Mapping[str, bytes]
    manifest: Mapping[str, Any]
    plan: Plan
    trajectory: Trajectory

    @property
    def mission(self) -> str:
        return str(self.manifest["mission"]["name"])

    @property
    def epsilon(self) -> float:
        return float(self.manifest["verification"]["epsilon"])

    @property
    def sample_period(self) -> float:
        return float(self.manifest["verification"]["sample_period"])

    @property
    def horizon(self) -> float:
        return self.trajectory.n_periods * self.trajectory.period

    @cached_property
    def scene(self) -> Scene:
        if MCAP_LOG not in self.files:
            return Scene(None, (), (), (), (), (), ())
        return read_scene(self.files[MCAP_LOG])

    @cached_property
    def flights(self) -> tuple[FloatArray, dict[str, FloatArray]]:
        """Times [K] and, per drone, positions [K, 3] every T_s, sampled by the primitives
        the build used (so between waypoints too)."""
        from missionc.vehicle.primitives import sample_arrays

        times = np.zeros(1)
        out: dict[str, FloatArray] = {}
        for d in self.trajectory.drones:
            times, pos, _v, _a = sample_arrays(
                np.asarray(d.positions, dtype=np.float64),
                np.asarray(d.velocities, dtype=np.float64),
                self.trajectory.period,
                self.sample_period,
            )
            out[d.drone] = pos
        return times, out

    @property
    def replan_event(self) -> EventMark | None:
        """The event this build is the replan of, if it is one."""
        section = self.manifest.get("replan")
        if not isinstance(section, Mapping):
            return None
        ev = section["event"]
        return EventMark(str(ev["name"]), str(ev["kind"]), float(ev["time_s"]))

    @cached_property
    def events(self) -> tuple[EventMark, ...]:
        """The events on this build's clock: the one it replans, and those of the mission
        file that its `replan/<event>/` sub-builds replan."""
        marks = [self.replan_event] if self.replan_event else []
        for sub in sub_builds(self.files):
            if not sub.startswith("replan/"):
                continue
            try:
                doc = json.loads(self.files[f"{sub}/manifest.json"])
                ev = doc["replan"]["event"]
                marks.append(EventMark(str(ev["name"]), str(ev["kind"]), float(ev["time_s"])))
            except (ValueError, KeyError, TypeError):
                continue
        return tuple(sorted({m for m in marks if m is not None}, key=lambda m: (m.time, m.name)))

    def sub_build(self, prefix: str) -> BuildData:
        return read_build(SubFiles(self.files, prefix), f"{self.where}/{prefix}")


def read_build(files: Mapping[str, bytes], where: str) -> BuildData:
    """Read one build; `MissionError` MC607 when it is not one, MC606 when its state is
    broken."""
    manifest = _json(files, MANIFEST, where)
    if not isinstance(manifest, dict) or not {"plan", "verification", "mission"} <= set(manifest):
        raise not_a_build(where, f"`{MANIFEST}` is not a missionc manifest")
    plan = plan_from_data(_json(files, STATE_PLAN, where), where=f"{where}/{STATE_PLAN}")
    trajectory = trajectory_from_data(
        _json(files, STATE_TRAJECTORY, where), where=f"{where}/{STATE_TRAJECTORY}"
    )
    return BuildData(where, files, manifest, plan, trajectory)
