"""A small MAVLink vehicle for the upload tests, written with pymavlink.

It sends an ArduPilot or PX4 HEARTBEAT on loopback UDP (127.0.0.1 only) and answers the
mission upload protocol (MISSION_COUNT → MISSION_REQUEST_INT ... MISSION_ITEM_INT →
MISSION_ACK), keeping every mission item it received.
"""

from __future__ import annotations

import socket
import threading
import time
from typing import Any

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mav


def free_udp_port() -> int:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = int(s.getsockname()[1])
    s.close()
    return port


class Vehicle:
    """Runs in a thread; `uploads` holds one list of MISSION_ITEM_INT per finished upload."""

    def __init__(self, autopilot: int, port: int) -> None:
        self.autopilot = autopilot
        self.conn: Any = mavutil.mavlink_connection(
            f"udpout:127.0.0.1:{port}", source_system=1, source_component=1, dialect="common"
        )
        self.uploads: list[list[Any]] = []
        self._items: list[Any] = []
        self._count = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self) -> Vehicle:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self.conn.close()

    def _run(self) -> None:
        last_beat = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            if now - last_beat > 0.2:
                self.conn.mav.heartbeat_send(
                    mav.MAV_TYPE_QUADROTOR, self.autopilot, 0, 0, mav.MAV_STATE_STANDBY
                )
                last_beat = now
            msg = self.conn.recv_match(blocking=True, timeout=0.05)
            if msg is not None:
                self._handle(msg)

    def _handle(self, msg: Any) -> None:
        kind = msg.get_type()
        src = (msg.get_srcSystem(), msg.get_srcComponent())
        if kind == "MISSION_COUNT" and msg.mission_type == mav.MAV_MISSION_TYPE_MISSION:
            self._count, self._items = msg.count, []
            self.conn.mav.mission_request_int_send(*src, 0, msg.mission_type)
        elif kind == "MISSION_ITEM_INT" and msg.seq == len(self._items):
            self._items.append(msg)
            if len(self._items) < self._count:
                self.conn.mav.mission_request_int_send(*src, len(self._items), msg.mission_type)
            else:
                self.uploads.append(self._items)
                self.conn.mav.mission_ack_send(*src, mav.MAV_MISSION_ACCEPTED, msg.mission_type)
        elif kind == "MISSION_CLEAR_ALL":
            self.conn.mav.mission_ack_send(*src, mav.MAV_MISSION_ACCEPTED, msg.mission_type)
        elif kind == "COMMAND_LONG":
            self.conn.mav.command_ack_send(msg.command, mav.MAV_RESULT_UNSUPPORTED)
