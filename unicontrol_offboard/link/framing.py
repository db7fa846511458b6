"""Split received bytes into MAVLink frames and decode them with pymavlink; count what is bad, never raise.

pymavlink's ``MAVLink.parse_buffer`` carries a partial frame across calls; on UDP that lets a truncated
datagram swallow the frames of the next one. Here the end of a datagram is a frame boundary, and on a stream
(TCP, serial) a frame that fails its CRC is not skipped wholesale: scanning resumes one byte after its start,
so a corrupted length byte cannot eat the good frames behind it. The CRC (with CRC_EXTRA) and the decoding
into pymavlink's message objects (MAVLink 2 zero-trimmed payloads) are :mod:`.codec`: the same objects as
pymavlink's ``MAVLink.decode``, a third of its time.

Counters (in :class:`LinkStats`): ``bad_frames`` counts corruption *episodes* (a run of junk, a CRC failure,
a truncated frame — and whatever follows it until the next good frame), ``crc_errors``, ``truncated_frames``
and ``junk_bytes`` the raw events, ``unknown_ids`` the well-formed frames of message ids the dialect does not
know (dropped; while resynchronising such a "frame" — which has no CRC we could check — is treated as noise).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from pymavlink.dialects.v20 import common as mavlink

from mavcodec import frame_crc_ok, unpack
from .tlog import frame_length

_MAGIC_V2 = 0xFD
_MAGIC_V1 = 0xFE
_MAX_BUFFER = 1 << 16  # a stream that never syncs must not grow the buffer without bound
_MAP = mavlink.mavlink_map


@dataclass
class LinkStats:
    """Counters of one session (all monotonic)."""

    bytes_in: int = 0
    bytes_out: int = 0
    frames_in: int = 0  # decoded, known messages
    frames_out: int = 0
    bad_frames: int = 0
    crc_errors: int = 0
    truncated_frames: int = 0
    junk_bytes: int = 0
    unknown_ids: int = 0
    foreign_frames: int = 0  # from systems/components other than the locked vehicle
    heartbeats_in: int = 0
    heartbeats_out: int = 0
    statustexts_in: int = 0
    states: int = 0
    states_superseded: int = 0  # newer state arrived before the caller took the older one
    states_nonfinite: int = 0
    odometry_frame_unsupported: int = 0
    actuator_msgs: int = 0
    controls_nonfinite: int = 0  # NaN/inf control values replaced by the safe value
    controls_clipped: int = 0  # values outside [-1, 1] clipped
    commands: int = 0
    command_retries: int = 0
    tlog_frames: int = 0

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


class FrameParser:
    """Feed bytes in, get decoded pymavlink messages out (with their raw frame bytes)."""

    def __init__(self, mav: mavlink.MAVLink, stats: LinkStats):
        self._mav = mav
        self._stats = stats
        self._buf = bytearray()
        self._resync = False

    def _bad(self) -> None:
        if not self._resync:
            self._stats.bad_frames += 1
            self._resync = True

    def _one_frame(self, data: bytes) -> list | None:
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
        self._stats.frames_in += 1
        return [(msg, msg._msgbuf)]

    def feed(self, data: bytes, datagram: bool) -> list:
        """Return ``[(msg, frame_bytes), …]`` for the good frames in ``data`` (plus carried-over bytes)."""
        stats = self._stats
        if datagram and not self._buf:
            one = self._one_frame(data)
            if one is not None:
                return one
        if self._buf:
            self._buf += data
            buf = self._buf
        else:
            buf = data
        out = []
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
            flen = frame_length(buf, i)
            end = i + flen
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
            frame = bytes(buf[i:end])
            try:
                msg = unpack(frame, cls)
            except Exception:  # a payload pymavlink cannot represent (hostile bytes)
                stats.crc_errors += 1
                self._bad()
                i += 1
                continue
            i = end
            self._resync = False
            stats.frames_in += 1
            out.append((msg, frame))
        if datagram:
            self._buf = bytearray()
            self._resync = False
        else:
            rest = buf[i:]
            if len(rest) > _MAX_BUFFER:
                stats.junk_bytes += len(rest)
                self._bad()
                rest = b""
            self._buf = bytearray(rest)
        return out
