"""Split received bytes into MAVLink frames and decode them; count what is bad, never raise.

pymavlink's ``MAVLink.parse_buffer`` carries a partial frame across calls; on UDP that lets a truncated
datagram swallow the frames of the next one. Here the end of a datagram is a frame boundary, and on a stream
(TCP, serial) a frame that fails its CRC is not skipped wholesale: scanning resumes one byte after its start,
so a corrupted length byte cannot eat the good frames behind it. The CRC (with CRC_EXTRA) and the decoding
into pymavlink's message objects (MAVLink 1 and 2, zero-trimmed payloads) are :mod:`.codec`; a datagram that
is exactly one intact MAVLink 2 frame (the usual one) is decoded without the scanner. Incoming MAVLink 2
signatures are skipped, not verified. Each message keeps its frame's bytes (``msg.get_msgbuf()``: a tlog
records them).

Counters (:class:`FrameStats`): ``bad_frames`` counts corruption *episodes* (a run of junk, a CRC failure,
a truncated frame — and whatever follows it until the next good frame), ``crc_errors``, ``truncated_frames``
and ``junk_bytes`` the raw events, ``unknown_ids`` the well-formed frames of message ids the dialect does not
know (dropped; while resynchronising such a "frame" — which has no CRC we could check — is treated as noise).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from pymavlink.dialects.v20 import common as mavlink

from .codec import frame_crc_ok, unpack

_MAGIC_V2 = 0xFD
_MAGIC_V1 = 0xFE
MAX_BUFFER = 1 << 16  # a partial frame is at most 280 bytes: a stream that never syncs must not grow the buffer
_MAP = mavlink.mavlink_map


@dataclass
class FrameStats:
    """Counters of the frames of one link (all monotonic); a session extends them with its own."""

    frames_in: int = 0  # decoded, known messages
    frames_out: int = 0
    bad_frames: int = 0
    crc_errors: int = 0
    truncated_frames: int = 0
    junk_bytes: int = 0
    unknown_ids: int = 0

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def frame_length(buf, start: int = 0) -> int:
    """Total length of the MAVLink frame starting at ``buf[start]`` (needs 3 bytes), or 0 if no magic."""
    magic = buf[start]
    if magic == _MAGIC_V2:
        return 12 + buf[start + 1] + (13 if buf[start + 2] & 0x01 else 0)
    if magic == _MAGIC_V1:
        return 8 + buf[start + 1]
    return 0


def starts_with_frame(data) -> bool:
    """Whether ``data`` begins with an intact MAVLink 2 frame of a message the dialect knows (CRC good):
    the test a datagram passes before its sender may become a UDP partner (:mod:`.udp`)."""
    n = len(data)
    if n < 12 or data[0] != _MAGIC_V2 or data[2] & ~0x01 or n < 12 + data[1] + (13 if data[2] & 0x01 else 0):
        return False
    cls = _MAP.get(data[7] | (data[8] << 8) | (data[9] << 16))
    return cls is not None and frame_crc_ok(data, 0, 10 + data[1], cls.crc_extra)


class FrameParser:
    """Feed bytes in, get decoded pymavlink messages out. ``stats``: any object with :class:`FrameStats`'
    counters (a session shares its own), by default a new :class:`FrameStats`."""

    def __init__(self, stats=None):
        self.stats = stats if stats is not None else FrameStats()
        self._buf = bytearray()
        self._resync = False

    def _bad(self) -> None:
        if not self._resync:
            self.stats.bad_frames += 1
            self._resync = True

    def _one_frame(self, data) -> list | None:
        """The usual datagram — exactly one intact MAVLink 2 frame of a known message — decoded without the
        scanner; None for anything else (the scanner then counts what is wrong)."""
        n = len(data)
        if n < 12 or data[0] != _MAGIC_V2 or data[2] & ~0x01 or n != 12 + data[1] + (13 if data[2] & 0x01 else 0):
            return None
        cls = _MAP.get(data[7] | (data[8] << 8) | (data[9] << 16))
        if cls is None or not frame_crc_ok(data, 0, 10 + data[1], cls.crc_extra):
            return None
        try:
            msg = unpack(bytes(data), cls)
        except Exception:  # a payload pymavlink cannot represent (hostile bytes)
            return None
        self._resync = False
        self.stats.frames_in += 1
        return [msg]

    def feed(self, data, datagram: bool) -> list:
        """The messages of the good frames in ``data`` (after the bytes carried over from the last call, on a
        stream). ``datagram``: ``data`` is one whole datagram, so its end is a frame boundary."""
        if datagram and not self._buf:
            one = self._one_frame(data)
            if one is not None:
                return one
        if self._buf:
            self._buf += data
            buf = self._buf
        else:
            buf = data
        out: list = []
        i = self._scan(buf, datagram, out)
        if datagram:
            self._buf = bytearray()
            self._resync = False
        else:
            rest = buf[i:]
            if len(rest) > MAX_BUFFER:
                self.stats.junk_bytes += len(rest)
                self._bad()
                rest = b""
            self._buf = bytearray(rest)
        return out

    def _scan(self, buf, datagram: bool, out: list) -> int:
        """Append the messages of the good frames in ``buf`` to ``out``; return where an incomplete frame
        starts (the length of ``buf`` when there is none)."""
        stats = self.stats
        i, n = 0, len(buf)
        while i < n:
            b = buf[i]
            if b != _MAGIC_V2 and b != _MAGIC_V1:
                j2, j1 = buf.find(b"\xfd", i), buf.find(b"\xfe", i)
                j = min(j for j in (j2, j1, n) if j >= 0)
                stats.junk_bytes += j - i
                self._bad()
                i = j
                continue
            if n - i < 3 or n - i < frame_length(buf, i):
                if not datagram:
                    break  # wait for the rest of the frame
                stats.truncated_frames += 1
                self._bad()
                i += 1
                continue
            end = i + frame_length(buf, i)
            if b == _MAGIC_V2:
                cls = _MAP.get(buf[i + 7] | (buf[i + 8] << 8) | (buf[i + 9] << 16))
                crc_end = end - (15 if buf[i + 2] & 0x01 else 2)
            else:
                cls = _MAP.get(buf[i + 5])
                crc_end = end - 2
            if cls is None:
                if self._resync:  # no CRC to check: while resynchronising it is more likely noise
                    i += 1
                    continue
                stats.unknown_ids += 1
                i = end
                continue
            if not frame_crc_ok(buf, i, crc_end, cls.crc_extra):
                stats.crc_errors += 1
                self._bad()
                i += 1
                continue
            try:
                msg = unpack(bytes(buf[i:end]), cls)
            except Exception:  # a payload pymavlink cannot represent (hostile bytes)
                stats.crc_errors += 1
                self._bad()
                i += 1
                continue
            i = end
            self._resync = False
            stats.frames_in += 1
            out.append(msg)
        return i
