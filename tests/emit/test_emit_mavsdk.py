"""MAVSDK (4.x, the in-process native binding) imports every .plan and .waypoints file and
uploads each sortie over the MAVLink mission protocol to a pymavlink vehicle on loopback UDP,
which checks it received exactly the items of the file."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import emit_scenario as S
import pytest
from emit_vehicle import Vehicle, free_udp_port

from missionc.emit import emit_artefacts
from missionc.ir.mission import AltitudeMode, Firmware

mavsdk = pytest.importorskip("mavsdk")
from mavsdk.plugins.mission_raw import MissionRaw  # noqa: E402

AUTOPILOT = {Firmware.ARDUPILOT: 3, Firmware.PX4: 12}  # MAV_AUTOPILOT_ARDUPILOTMEGA, _PX4
FRAME_GLOBAL_INT = 5


def _rows(path: Path) -> list[list[str]]:
    lines = path.read_text(encoding="ascii").split("\n")
    return [ln.split("\t") for ln in lines[1:] if ln]


def _upload_rows(path: Path, fw: Firmware) -> list[list[str]]:
    """The rows an upload sends: the file's home row (row 0) only where the firmware takes
    a home item (ArduPilot); renumbered from 0 on PX4."""
    rows = _rows(path)
    if fw is Firmware.ARDUPILOT:
        return rows
    return [[str(i), "1" if i == 0 else "0", *r[2:]] for i, r in enumerate(rows[1:])]


FENCE_VERTEX_INCLUSION = 5001  # MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION
RALLY_POINT = 5100  # MAV_CMD_NAV_RALLY_POINT


def _same(item: Any, row: list[str], seq: int) -> None:
    """An item (imported or received) equals a row of the waypoint file."""
    frame = int(row[2])
    assert item.seq == seq
    if seq == 0 and frame == 0:  # home: MAVSDK writes it as MAV_FRAME_GLOBAL_INT
        assert item.frame in (0, FRAME_GLOBAL_INT)
    else:
        assert item.frame == frame
    assert item.command == int(row[3])
    assert item.autocontinue == int(row[11])
    for got, want in zip(
        (item.param1, item.param2, item.param3, item.param4), row[4:8], strict=True
    ):
        assert got == pytest.approx(float(want), abs=1e-5)
    if frame == 2:
        assert (item.x, item.y) == (0, 0)
    else:
        assert item.x == round(float(row[8]) * 1e7) and item.y == round(float(row[9]) * 1e7)
    assert item.z == pytest.approx(float(row[10]), abs=1e-4)


@pytest.fixture(scope="module", params=[Firmware.ARDUPILOT, Firmware.PX4], ids=lambda f: f.value)
def link(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[tuple[Firmware, Path, Any, Vehicle]]:
    fw: Firmware = request.param
    mode = AltitudeMode.RELATIVE if fw is Firmware.ARDUPILOT else AltitudeMode.AMSL
    m, p, t, v = S.build(firmware=fw, altitude_mode=mode)
    folder = tmp_path_factory.mktemp(fw.value)
    for rel, data in emit_artefacts(m, p, t, v, tool_version="0.1.0").items():
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_bytes(data)
    port = free_udp_port()
    with Vehicle(AUTOPILOT[fw], port) as vehicle:
        md = mavsdk.Mavsdk(
            mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.GROUND_STATION)
        )
        try:
            md.add_any_connection(f"udpin://127.0.0.1:{port}")
            system = md.first_autopilot(10.0)
            assert system is not None, "MAVSDK found no autopilot"
            yield fw, folder, MissionRaw(system), vehicle
        finally:
            md.destroy()


def _sorties(folder: Path) -> list[Path]:
    found = sorted(folder.glob("*/sortie-*.plan"))
    assert [f"{f.parent.name}/{f.name}" for f in found] == [
        "d1/sortie-0.plan",
        "d1/sortie-1.plan",
        "d2/sortie-0.plan",
    ]
    return found


def test_mavsdk_imports_plan_files(link: tuple[Firmware, Path, Any, Vehicle]) -> None:
    fw, folder, mission_raw, _vehicle = link
    for plan in _sorties(folder):
        rows = _upload_rows(plan.with_suffix(".waypoints"), fw)
        data = mission_raw.import_qgroundcontrol_mission(str(plan))
        # On ArduPilot MAVSDK puts plannedHomePosition first: the same rows as the WPL file;
        # on PX4 it leaves home out, as the upload must.
        assert len(data.mission_items) == len(rows)
        for seq, (item, row) in enumerate(zip(data.mission_items, rows, strict=True)):
            _same(item, row, seq)
        # The workspace as an inclusion polygon, a rally point per station.
        fence = data.geofence_items
        assert [f.command for f in fence] == [FENCE_VERTEX_INCLUSION] * 4
        assert all(f.param1 == 4 and f.mission_type == 1 for f in fence)
        rally = data.rally_items
        assert [r.command for r in rally] == [RALLY_POINT] * 2
        assert all(r.mission_type == 2 and r.z > 0 for r in rally)


def test_mavsdk_imports_waypoint_files(link: tuple[Firmware, Path, Any, Vehicle]) -> None:
    fw, folder, mission_raw, _vehicle = link
    for plan in _sorties(folder):
        wpl = plan.with_suffix(".waypoints")
        rows = _rows(wpl)
        items = mission_raw.import_mission_planner_mission(str(wpl)).mission_items
        if fw is Firmware.ARDUPILOT:
            # MAVSDK 4.1 assumes no home row and inserts a copy of row 0 as home; our row 0
            # already is home (Mission Planner's convention), so the copy is the extra item.
            assert len(items) == len(rows) + 1
            assert (items[0].x, items[0].y, items[0].z) == (items[1].x, items[1].y, items[1].z)
            items = items[1:]
            for i, it in enumerate(items):
                it.seq, it.current = i, int(i == 0)
        assert len(items) == len(rows)
        for seq, (item, row) in enumerate(zip(items, rows, strict=True)):
            _same(item, row, seq)


def test_mavsdk_uploads_every_sortie(link: tuple[Firmware, Path, Any, Vehicle]) -> None:
    fw, folder, mission_raw, vehicle = link
    for plan in _sorties(folder):
        rows = _upload_rows(plan.with_suffix(".waypoints"), fw)
        items = mission_raw.import_qgroundcontrol_mission(str(plan)).mission_items
        before = len(vehicle.uploads)
        mission_raw.upload_mission(items)
        assert len(vehicle.uploads) == before + 1
        received = vehicle.uploads[-1]
        assert len(received) == len(rows)
        for seq, (msg, row) in enumerate(zip(received, rows, strict=True)):
            _same(msg, row, seq)
            assert msg.mission_type == 0
    del fw
