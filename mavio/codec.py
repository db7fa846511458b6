"""Fast MAVLink 2 packing and unpacking of pymavlink message objects (same bytes, same objects).

pymavlink's ``msg.pack(mav)`` and ``MAVLink.decode(buf)`` are general (signing, MAVLink 1, checks in
Python) and cost 5-13 µs per message; the lockstep loop pays that for every message both ways. This
module does the same work with per-message-class code generated once from pymavlink's own metadata
(``ordered_fieldnames``, ``lengths``, ``orders``, ``unpacker``, ``crc_extra``): one ``struct`` call
for the payload, the MAVLink 2 zero-byte trimming of the payload, the header, and the CRC-16/MCRF4XX
with the message's CRC_EXTRA (fastcrc, which pymavlink itself uses when installed). ``unpack`` returns
the same pymavlink message object ``MAVLink.decode`` would (fields, header, ``get_srcSystem()``, …);
``constructor(cls)`` builds the objects a sender fills in, without pymavlink's ``__init__`` chain.

``pack`` increments the sender's sequence number (``mav.seq``), as ``MAVLink.send`` does. Signed
sending (``mav.signing.sign_outgoing``) falls back to pymavlink. tests/mavio/test_codec.py checks
both directions against pymavlink for every message of the dialect.
"""

from __future__ import annotations

import inspect
import struct

from pymavlink.dialects.v20 import common as mavlink

try:
    from fastcrc.crc16 import mcrf4xx as _mcrf4xx
except ImportError:  # pragma: no cover - pymavlink installs fastcrc; without it use pymavlink's CRC
    def _mcrf4xx(data, initial=0xFFFF):
        c = mavlink.x25crc()
        c.crc = initial
        c.accumulate(bytes(data))
        return c.crc

_HEADER = struct.Struct("<BBBBBBBHB")
_CRC = struct.Struct("<H")
_MAP = mavlink.mavlink_map
_Header = mavlink.MAVLink_header
_packers: dict = {}
_unpackers: dict = {}


def crc16(data) -> int:
    """CRC-16/MCRF4XX of ``data`` (a bytes-like object) as MAVLink computes it (init 0xFFFF)."""
    return _mcrf4xx(data, 0xFFFF)


def _payload_packer(cls):
    """``f(msg) -> payload bytes`` (untrimmed) generated from the class's wire order."""
    items = []
    chars = {name for name, t in zip(cls.fieldnames, cls.fieldtypes) if t == "char"}
    for name, n in zip(cls.ordered_fieldnames, cls.lengths):
        if name in chars:
            items.append(f"m._{name}_raw")  # pymavlink keeps the bytes of a char[] field there
        elif n > 1:
            items += [f"m.{name}[{i}]" for i in range(n)]
        else:
            items.append(f"m.{name}")
    code = f"lambda m: _pack({', '.join(items)})"
    return eval(code, {"_pack": cls.unpacker.pack})  # noqa: S307 - code built from pymavlink metadata only


def _args_unpacker(cls):
    """``f(payload tuple, header, frame, crc) -> message`` generated from the class's metadata.

    Classes with text (char[]) fields go through their constructor (it decodes the text); the others get
    their attributes in one dict: those the constructor sets (taken from one instance) and the fields."""
    lengths, orders = cls.lengths, cls.orders
    sample = cls.unpacker.unpack(bytes(cls.unpacker.size))
    items = []
    for order in orders:
        n = lengths[order]
        tip = sum(lengths[:order])
        if n == 1 or isinstance(sample[tip], bytes):
            items.append(f"t[{tip}].rstrip(b'\\x00')" if isinstance(sample[tip], bytes) else f"t[{tip}]")
        else:
            items.append(f"list(t[{tip}:{tip + n}])")
    if "char" in cls.fieldtypes:
        code = (f"def make(t, header, frame, crc):\n"
                f"    m = cls({', '.join(items)})\n"
                f"    m._header, m._msgbuf, m._crc, m._payload = header, frame, crc, frame[6:-2]\n"
                f"    return m\n")
        env = {"cls": cls}
    else:
        proto = cls(*(list(x) if isinstance(x, list) else x for x in (
            eval(f"lambda t: ({', '.join(items)},)")(sample))))  # noqa: S307
        base = {k: v for k, v in proto.__dict__.items() if k not in cls.fieldnames}
        base.pop("_header"), base.pop("_msgbuf"), base.pop("_crc"), base.pop("_payload")
        fields = ", ".join(f"{name!r}: {item}" for name, item in zip(cls.fieldnames, items))
        consts = ", ".join(f"{k!r}: base[{k!r}]" for k in base)
        code = (f"def make(t, header, frame, crc):\n"
                f"    m = new(cls)\n"
                f"    m.__dict__ = {{'_header': header, '_msgbuf': frame, '_crc': crc, '_payload': frame[6:-2], "
                f"{consts}, {fields}}}\n"
                f"    return m\n")
        env = {"cls": cls, "new": object.__new__, "base": base}
    exec(code, env)  # noqa: S102 - code built from pymavlink metadata only
    return env["make"]


def constructor(cls):
    """A function that builds ``cls(*args)`` — the same object, attribute for attribute — without running
    pymavlink's ``__init__`` chain (a third of the cost). Classes with text fields keep their constructor."""
    if "char" in cls.fieldtypes:
        return cls
    sig = inspect.signature(cls.__init__)
    params = list(sig.parameters.values())[1:]
    proto = cls(*(p.default if p.default is not p.empty else 0 for p in params))
    base = {k: v for k, v in proto.__dict__.items() if k not in cls.fieldnames and k not in ("_msgbuf", "_header")}
    args = ", ".join(p.name if p.default is p.empty else f"{p.name}={p.default!r}" for p in params)
    fields = ", ".join(f"{name!r}: {name}" for name in cls.fieldnames)
    consts = ", ".join(f"{k!r}: base[{k!r}]" for k in base)
    code = (f"def make({args}):\n"
            f"    m = new(cls)\n"
            f"    m.__dict__ = {{'_header': header, '_msgbuf': bytearray(), {consts}, {fields}}}\n"
            f"    return m\n")
    env = {"cls": cls, "new": object.__new__, "base": base, "header": proto.get_header()}
    exec(code, env)  # noqa: S102 - code built from pymavlink metadata only
    return env["make"]


def pack(msg, mav) -> bytes:
    """The MAVLink 2 frame of ``msg`` from ``mav``'s system/component, with its next sequence number."""
    if mav.signing.sign_outgoing:
        buf = msg.pack(mav)
        mav.seq = (mav.seq + 1) & 0xFF
        return buf
    cls = type(msg)
    f = _packers.get(cls)
    if f is None:
        f = _packers[cls] = _payload_packer(cls)
    payload = f(msg).rstrip(b"\x00") or b"\x00"
    mid = cls.id
    seq = mav.seq
    mav.seq = (seq + 1) & 0xFF
    head = _HEADER.pack(0xFD, len(payload), 0, 0, seq, mav.srcSystem, mav.srcComponent, mid & 0xFFFF, mid >> 16)
    body = head + payload
    crc = _mcrf4xx(cls.crc_extra.to_bytes(1, "little"), _mcrf4xx(memoryview(body)[1:], 0xFFFF))
    return body + _CRC.pack(crc)


def unpack(frame, cls=None):
    """The pymavlink message of one whole frame (bytes or bytearray, MAVLink 1 or 2; signature not
    checked) whose CRC is already known to be good, or None for an id the dialect does not know."""
    if frame[0] == 0xFD:
        plen, incompat, compat, seq, sysid, compid = frame[1], frame[2], frame[3], frame[4], frame[5], frame[6]
        mid = frame[7] | (frame[8] << 8) | (frame[9] << 16)
        start = 10
    else:
        plen, incompat, compat, seq, sysid, compid, mid = frame[1], 0, 0, frame[2], frame[3], frame[4], frame[5]
        start = 6
    if cls is None:
        cls = _MAP.get(mid)
        if cls is None:
            return None
    f = _unpackers.get(cls)
    if f is None:
        f = _unpackers[cls] = _args_unpacker(cls)
    u = cls.unpacker
    size = u.size
    payload = bytes(frame[start:start + plen])
    if plen < size:
        payload += bytes(size - plen)  # MAVLink 2 trims trailing zeros
    elif plen > size:
        payload = payload[:size]  # extensions we do not know
    return f(u.unpack(payload), _Header(mid, incompat, compat, plen, seq, sysid, compid), frame,
             frame[start + plen] | (frame[start + plen + 1] << 8))


def frame_crc_ok(buf, pos: int, crc_end: int, crc_extra: int) -> bool:
    """Whether the frame starting at ``buf[pos]`` (CRC bytes at ``buf[crc_end:crc_end + 2]``) is intact."""
    crc = _mcrf4xx(crc_extra.to_bytes(1, "little"), _mcrf4xx(memoryview(buf)[pos + 1:crc_end], 0xFFFF))
    return crc == (buf[crc_end] | (buf[crc_end + 1] << 8))
