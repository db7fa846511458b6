"""MAVLink framing over a byte transport, with counted, never-fatal handling of bad input.

A :class:`MavlinkLink` turns bytes from a :mod:`plant.transport` into pymavlink message objects and
back. Its own frame scanner (MAVLink 1 ``0xFE`` and 2 ``0xFD`` frames) checks each frame's CRC with
the message's ``crc_extra`` from pymavlink's ``common`` dialect before decoding; a frame that fails
is counted and the scanner resynchronises one byte later, so a truncated or corrupted frame costs
only itself, not the valid frames that follow it. Unknown message ids are counted and skipped.
Incoming MAVLink 2 signatures are skipped (not verified). Packing and decoding are
:mod:`mavcodec` (pymavlink's bytes and message objects, a few times faster); every message
sent carries the link's next sequence number.

:class:`InProcessLink` is the same interface without bytes: two ends of a pipe that hand message
objects to each other synchronously. The software Pixhawk uses it to be the HIL peer of
:mod:`plant.hil` inside one process — the same bridge code as for a real PX4 on TCP or serial.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Callable

from pymavlink.dialects.v20 import common as mavlink

from mavcodec import frame_crc_ok, pack, unpack
from plant.transport import Transport

_MAP = mavlink.mavlink_map
_V2_HEADER, _V1_HEADER = 10, 6
_MAX_BUFFER = 1 << 20


@dataclass
class LinkStats:
    """Counters a caller can show or assert on; ``bad_frames`` = CRC failures + truncated frames."""

    received: int = 0
    sent: int = 0
    bad_crc: int = 0
    truncated: int = 0
    unknown_id: int = 0
    decode_errors: int = 0
    garbage_bytes: int = 0
    by_id: dict[int, int] = field(default_factory=dict)

    @property
    def bad_frames(self) -> int:
        return self.bad_crc + self.truncated + self.decode_errors


class MavlinkLink:
    """MAVLink 2 session over one transport: ``send(msg)``, ``poll() -> list[msg]``."""

    def __init__(self, transport: Transport, system_id: int = 1, component_id: int = 1):
        self.transport = transport
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True
        self.stats = LinkStats()
        self._buf = bytearray()
        self._pending: deque = deque()

    # ------------------------------------------------------------------ sending
    def send(self, msg) -> None:
        self.transport.write(pack(msg, self.mav))
        self.stats.sent += 1

    def send_bytes(self, data: bytes) -> None:
        """Raw bytes (tests of bad input use this through their own link)."""
        self.transport.write(data)

    # ---------------------------------------------------------------- receiving
    def fileno(self) -> int:
        return self.transport.fileno()

    def poll(self) -> list:
        """Read what the transport has and return the complete, valid messages (maybe none)."""
        out = list(self._pending)
        self._pending.clear()
        datagram = self.transport.datagram
        for chunk in self.transport.read():
            if datagram and not self._buf and self._one_frame(chunk, out):
                continue  # the usual datagram: exactly one intact frame
            self._buf += chunk
            out.extend(self._scan())
            if self.transport.datagram and self._buf:
                # a datagram ends mid-frame: that frame is truncated; frames behind its start may be whole
                self.stats.truncated += 1
                while self._buf:
                    del self._buf[0]
                    out.extend(self._scan())
        if len(self._buf) > _MAX_BUFFER:
            self.stats.garbage_bytes += len(self._buf)
            self._buf.clear()
        return out

    def next_message(self):
        """One message at a time (keeps the rest for the next call); None if nothing is there."""
        if not self._pending:
            self._pending.extend(self.poll())
        return self._pending.popleft() if self._pending else None

    def _one_frame(self, chunk: bytes, out: list) -> bool:
        """If ``chunk`` is exactly one intact MAVLink 2 frame of a known message, decode it into ``out``
        (True); anything else (False) goes through :meth:`_scan`."""
        n = len(chunk)
        if n < 12 or chunk[0] != 0xFD or chunk[2] & ~0x01:
            return False
        plen = chunk[1]
        if n != 12 + plen + (13 if chunk[2] & 0x01 else 0):
            return False
        msgid = chunk[7] | (chunk[8] << 8) | (chunk[9] << 16)
        cls = _MAP.get(msgid)
        if cls is None or not frame_crc_ok(chunk, 0, 10 + plen, cls.crc_extra):
            return False  # counted by the scanner
        try:
            msg = unpack(chunk, cls)
        except Exception:  # struct errors on malformed payloads
            return False
        st = self.stats
        st.received += 1
        st.by_id[msgid] = st.by_id.get(msgid, 0) + 1
        out.append(msg)
        return True

    def _scan(self) -> list:
        buf, out, pos = self._buf, [], 0
        n = len(buf)
        while pos < n:
            v2 = buf.find(b"\xfd", pos)
            v1 = buf.find(b"\xfe", pos)
            start = min(i for i in (v1, v2, n) if i >= 0)
            if start > pos:
                self.stats.garbage_bytes += start - pos
                pos = start
            if pos >= n:
                break
            if buf[pos] == 0xFD:
                if n - pos < _V2_HEADER:
                    break
                plen, incompat = buf[pos + 1], buf[pos + 2]
                if incompat & ~0x01:
                    self.stats.garbage_bytes += 1  # unknown incompatibility flag: not a frame start
                    pos += 1
                    continue
                msgid = buf[pos + 7] | (buf[pos + 8] << 8) | (buf[pos + 9] << 16)
                flen = _V2_HEADER + plen + 2 + (13 if incompat & 0x01 else 0)
                crc_end = pos + _V2_HEADER + plen
            else:
                if n - pos < _V1_HEADER:
                    break
                plen, msgid = buf[pos + 1], buf[pos + 5]
                flen = _V1_HEADER + plen + 2
                crc_end = pos + _V1_HEADER + plen
            if n - pos < flen:
                break  # wait for the rest of the frame
            cls = _MAP.get(msgid)
            if cls is None:
                self.stats.unknown_id += 1
                pos += flen
                continue
            if not frame_crc_ok(buf, pos, crc_end, cls.crc_extra):
                self.stats.bad_crc += 1
                pos += 1  # resynchronise on the next byte
                continue
            try:
                msg = unpack(bytes(buf[pos:pos + flen]), cls)
            except Exception:  # struct errors on malformed payloads
                self.stats.decode_errors += 1
                pos += 1
                continue
            pos += flen
            self.stats.received += 1
            self.stats.by_id[msgid] = self.stats.by_id.get(msgid, 0) + 1
            out.append(msg)
        del buf[:pos]
        return out

    def close(self) -> None:
        self.transport.close()


class InProcessLink:
    """One end of an in-process message pipe; ``send`` delivers to the other end at once.

    If the other end has a ``handler`` the message is handed to it synchronously (so a lockstep peer
    answers before ``send`` returns); otherwise it waits in the other end's inbox for ``poll``.
    """

    def __init__(self) -> None:
        self.peer: InProcessLink | None = None
        self.handler: Callable | None = None
        self.inbox: deque = deque()
        self.stats = LinkStats()

    @staticmethod
    def pair() -> tuple["InProcessLink", "InProcessLink"]:
        a, b = InProcessLink(), InProcessLink()
        a.peer, b.peer = b, a
        return a, b

    def send(self, msg) -> None:
        self.stats.sent += 1
        peer = self.peer
        peer.stats.received += 1
        if peer.handler is not None:
            peer.handler(msg)
        else:
            peer.inbox.append(msg)

    def fileno(self) -> int | None:
        return None

    def poll(self) -> list:
        out = list(self.inbox)
        self.inbox.clear()
        return out

    def next_message(self):
        return self.inbox.popleft() if self.inbox else None

    def close(self) -> None:
        pass
