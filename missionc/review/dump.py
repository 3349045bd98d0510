"""`missionc dump FILE.mcap`: an MCAP log as text, one line per message, for `git diff`.

Input: the bytes of an MCAP file. Output: lines `topic<TAB>log time (s, 9 decimals)<TAB>
canonical JSON of the message` (numbers written as the file wrote them), in log-time order
(ties by topic, then by sequence), after one line per metadata record
(`metadata<TAB>name<TAB>JSON`). A message that is not JSON is shown by its encoding, size
and sha256. The CRCs are checked: a damaged file is an error, not a shorter text.
"""

from __future__ import annotations

import hashlib
import io
import json
from collections.abc import Iterator
from decimal import Decimal

from missionc.emit.canonical import canonical_json


def log_time(ns: int) -> str:
    """Nanoseconds as seconds with nine decimals, exactly."""
    sign = "-" if ns < 0 else ""
    sec, nsec = divmod(abs(ns), 1_000_000_000)
    return f"{sign}{sec}.{nsec:09d}"


def _payload(encoding: str, data: bytes) -> str:
    if encoding == "json":
        try:
            return canonical_json(json.loads(data, parse_float=Decimal)).decode("utf-8")
        except ValueError:
            pass
    return f"<{encoding} {len(data)} bytes sha256 {hashlib.sha256(data).hexdigest()}>"


def dump_lines(data: bytes) -> Iterator[str]:
    """The text form of an MCAP log, line by line (no newlines)."""
    from mcap.reader import make_reader

    reader = make_reader(io.BytesIO(data), validate_crcs=True)
    for record in sorted(reader.iter_metadata(), key=lambda m: m.name):
        yield f"metadata\t{record.name}\t{canonical_json(dict(record.metadata)).decode()}"
    rows = []
    for _schema, channel, message in reader.iter_messages(log_time_order=True):
        rows.append((message.log_time, channel.topic, message.sequence, channel, message))
    rows.sort(key=lambda r: (r[0], r[1], r[2]))
    for t, topic, _seq, channel, message in rows:
        yield f"{topic}\t{log_time(t)}\t{_payload(channel.message_encoding, message.data)}"


def dump_mcap(data: bytes) -> str:
    """The whole text, a newline after every line."""
    return "".join(line + "\n" for line in dump_lines(data))
