"""One end of a MAVLink link: a transport, a frame parser and an encoder, as the plant's links use them.

``send(msg)`` packs a message (MAVLink 2, this end's system/component id, the next sequence number:
:func:`~.codec.pack`) and writes it; ``poll()`` reads what the transport has (bounded: a flood must not
starve the caller) and returns the decoded messages; ``next_message()`` hands them out one at a time. Bad
input is counted in ``stats`` (:class:`~.framing.FrameStats`) and dropped, never raised; the transport's
own counters are ``transport.stats``. The offboard ``Session`` composes the same three parts itself (it
also logs frames and tracks a vehicle).
"""

from __future__ import annotations

from collections import deque

from pymavlink.dialects.v20 import common as mavlink

from .codec import pack
from .framing import FrameParser, FrameStats
from .transport import Transport, open_transport
from .url import LinkUrl

MAX_READS = 64  # reads per poll


class Endpoint:
    """MAVLink 2 over one transport: ``send(msg)``, ``poll() -> [msg]``, ``next_message()``, ``fileno()``."""

    def __init__(self, transport: Transport, system_id: int = 1, component_id: int = 1):
        self.transport = transport
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.stats = FrameStats()
        self.parser = FrameParser(self.stats)
        self._pending: deque = deque()

    @classmethod
    def open(cls, url: str | LinkUrl, system_id: int = 1, component_id: int = 1, **options) -> "Endpoint":
        """Open the transport ``url`` names (``options`` go to it) and wrap it."""
        return cls(open_transport(url, **options), system_id, component_id)

    def send(self, msg) -> None:
        self.transport.write(pack(msg, self.mav))
        self.stats.frames_out += 1

    def send_bytes(self, data: bytes) -> None:
        """Raw bytes, as they are (tests of bad input)."""
        self.transport.write(data)

    def fileno(self) -> int | None:
        return self.transport.fileno()

    def _read(self) -> list:
        """Decode what the transport has now (at most ``MAX_READS`` reads); the first read is the fast path."""
        transport = self.transport
        data = transport.read(0.0)
        if not data:
            return []
        feed, datagram = self.parser.feed, transport.datagram
        out = feed(data, datagram)  # a new list: ours to extend
        for _ in range(MAX_READS - 1):
            data = transport.read(0.0)
            if not data:
                break
            out += feed(data, datagram)
        return out

    def poll(self) -> list:
        """The messages that arrived since the last call (maybe none); never waits."""
        if not self._pending:
            return self._read()
        out = list(self._pending)
        self._pending.clear()
        return out + self._read()

    def next_message(self):
        """One message at a time (keeps the rest for the next call); None if nothing is there."""
        pending = self._pending
        if pending:
            return pending.popleft()
        msgs = self._read()
        if not msgs:
            return None
        if len(msgs) > 1:
            pending.extend(msgs[1:])
        return msgs[0]

    def describe(self) -> str:
        return self.transport.describe()

    def close(self) -> None:
        self.transport.close()
