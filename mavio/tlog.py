"""Telemetry logs (``.tlog``) in pymavlink's format, and a transport that replays one.

A tlog is a sequence of records ``8-byte big-endian µs UNIX timestamp + one raw MAVLink frame`` — what
``pymavlink.mavutil.mavlink_connection("x.tlog")`` (MAVProxy, QGroundControl, ``mavlogdump.py``) reads.
The offboard session writes one record per frame it sends and per frame it decodes; what the parser drops
(CRC errors, unknown ids, line noise, a truncated datagram) is counted there but not logged.

:class:`TlogReplayTransport` feeds the frames of a log back through the ordinary transport interface (one
frame per ``read``), so a recorded session replays offline and exactly (STYLE example 8). What the session
writes to it is kept in ``written``.
"""

from __future__ import annotations

import struct
import time
from typing import BinaryIO, Iterator

from .errors import TransportError
from .framing import frame_length
from .transport import Transport
from .url import LinkUrl

_STAMP = struct.Struct(">Q")


class TlogWriter:
    """Append frames to a ``.tlog`` file. Not thread-safe by itself (the session serialises writes)."""

    def __init__(self, path, *, buffering: int = 1 << 16):
        self.path = str(path)
        try:
            self._f: BinaryIO | None = open(self.path, "wb", buffering=buffering)
        except OSError as exc:
            raise TransportError(f"cannot open tlog {self.path}: {exc.strerror}") from exc
        self.frames = 0

    def write(self, frame: bytes, time_us: int | None = None) -> None:
        if self._f is None:
            return
        if time_us is None:
            time_us = time.time_ns() // 1000
        self._f.write(_STAMP.pack(time_us) + frame)
        self.frames += 1

    def flush(self) -> None:
        if self._f is not None:
            self._f.flush()

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None

    @property
    def closed(self) -> bool:
        return self._f is None


def iter_tlog(path) -> Iterator[tuple[int, bytes]]:
    """Yield ``(time_us, frame)`` of every record; stops at the first record that is not a frame."""
    with open(path, "rb") as f:
        data = f.read()
    i, n = 0, len(data)
    while i + 8 + 3 <= n:
        (t_us,) = _STAMP.unpack_from(data, i)
        length = frame_length(data, i + 8)
        if length == 0 or i + 8 + length > n:
            return
        yield t_us, data[i + 8 : i + 8 + length]
        i += 8 + length


class TlogReplayTransport(Transport):
    """Replay a tlog's frames, one per ``read``. ``realtime=True`` honours the recorded timing."""

    datagram = True

    def __init__(self, url: LinkUrl, realtime: bool = False):
        super().__init__(url)
        try:
            self._records = list(iter_tlog(url.device))
        except OSError as exc:
            raise TransportError(f"{url.text}: cannot read tlog {url.device}: {exc.strerror}") from exc
        self._next = 0
        self.realtime = realtime
        self.written: list[bytes] = []
        self._t0_wall = time.monotonic()
        self._t0_log = self._records[0][0] if self._records else 0

    @property
    def exhausted(self) -> bool:
        return self._next >= len(self._records)

    def read(self, timeout_s: float) -> bytes:
        if self.exhausted:
            if timeout_s > 0.0:
                time.sleep(timeout_s)
            return b""
        t_us, frame = self._records[self._next]
        if self.realtime:
            wait = (t_us - self._t0_log) * 1e-6 - (time.monotonic() - self._t0_wall)
            if wait > 0.0:
                if wait > timeout_s:
                    time.sleep(max(timeout_s, 0.0))
                    return b""
                time.sleep(wait)
        self._next += 1
        return frame

    def write(self, data: bytes) -> None:
        self.written.append(bytes(data))

    def describe(self) -> str:
        return f"{self.url} ({len(self._records)} frames)"
