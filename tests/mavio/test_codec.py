"""The fast MAVLink codec (mavio.codec, shared by the offboard link and the plant) against
pymavlink itself: for every message of the common dialect, random field values, the same frame bytes as
``msg.pack(mav)`` (with the sequence number advancing) and the same decoded fields and header as
``MAVLink.decode``."""

from __future__ import annotations

import random
import struct

import pytest
from pymavlink.dialects.v20 import common as mavlink

from mavio import codec

CODECS = [pytest.param(codec, id="mavio.codec")]


def _value(rng: random.Random, ftype: str, n: int):
    if ftype == "char":
        return bytes(rng.choice(b"abcxyz") for _ in range(rng.randrange(0, (n or 1) + 1)))

    def one():
        if rng.random() < 0.3:
            return 0  # zeros at the end of a payload are trimmed on the wire (MAVLink 2)
        if ftype == "float":
            return struct.unpack("<f", struct.pack("<f", rng.uniform(-1e3, 1e3)))[0]
        if ftype == "double":
            return rng.uniform(-1e6, 1e6)
        bits = int("".join(c for c in ftype if c.isdigit()))
        if ftype.startswith("u"):
            return rng.randrange(0, 1 << bits)
        return rng.randrange(-(1 << (bits - 1)), 1 << (bits - 1))

    return [one() for _ in range(n)] if n else one()


def _random_message(cls, rng):
    args = []
    for name, ftype in zip(cls.fieldnames, cls.fieldtypes):
        args.append(_value(rng, ftype, cls.array_lengths[cls.ordered_fieldnames.index(name)]))
    return cls(*args)


@pytest.mark.parametrize("c", CODECS)
def test_every_message_packs_and_decodes_as_pymavlink_does(c):
    rng = random.Random(4)
    for cls in mavlink.mavlink_map.values():
        for trial in range(3):
            msg = _random_message(cls, rng)
            ref_mav, mav = mavlink.MAVLink(None, 7, 9), mavlink.MAVLink(None, 7, 9)
            ref_mav.seq = mav.seq = 127 * trial
            ref = msg.pack(ref_mav)
            assert c.pack(msg, mav) == ref, cls.msgname
            assert mav.seq == (127 * trial + 1) % 256  # MAVLink.send's increment, which msg.pack leaves out
            want = mavlink.MAVLink(None, 1, 1).decode(bytearray(ref))
            got = c.unpack(ref)
            assert type(got) is type(want)
            for name in cls.fieldnames:
                assert getattr(got, name) == getattr(want, name), (cls.msgname, name)
            assert got.to_dict() == want.to_dict() and got.get_fieldnames() == want.get_fieldnames()
            assert {k: v for k, v in vars(got).items() if k not in ("_header", "_payload")} == \
                {k: v for k, v in vars(want).items() if k not in ("_header", "_payload")}
            assert (got.get_srcSystem(), got.get_srcComponent(), got.get_seq(), got.get_msgId(), got.get_crc()) \
                == (want.get_srcSystem(), want.get_srcComponent(), want.get_seq(), want.get_msgId(), want.get_crc())
            assert c.frame_crc_ok(ref, 0, len(ref) - 2, cls.crc_extra)
            bad = bytearray(ref)
            bad[-3] ^= 0x40
            assert not c.frame_crc_ok(bad, 0, len(bad) - 2, cls.crc_extra)


@pytest.mark.parametrize("c", CODECS)
def test_mavlink1_frames_longer_payloads_and_unknown_ids(c):
    msg = mavlink.MAVLink_attitude_message(1234, 0.1, -0.2, 0.3, 0.0, 0.5, -0.6)
    v1 = msg.pack(mavlink.MAVLink(None, 3, 4), force_mavlink1=True)
    got = c.unpack(v1)
    assert (got.time_boot_ms, got.pitch, got.get_srcSystem(), got.get_srcComponent()) == \
        (1234, pytest.approx(-0.2), 3, 4)
    frame = bytearray(c.pack(msg, mavlink.MAVLink(None, 1, 1)))
    frame[7:10] = (0xFF, 0xFF, 0xFF)  # an id this dialect does not know
    assert c.unpack(bytes(frame)) is None


@pytest.mark.parametrize("c", CODECS)
def test_signed_sending_falls_back_to_pymavlink(c):
    mav, ref_mav = mavlink.MAVLink(None, 1, 1), mavlink.MAVLink(None, 1, 1)
    for m in (mav, ref_mav):
        m.signing.secret_key = bytes(32)
        m.signing.sign_outgoing = True
        m.signing.timestamp = 1000
    msg = mavlink.MAVLink_heartbeat_message(2, 12, 0, 0, 4, 3)
    assert c.pack(msg, mav) == msg.pack(ref_mav)
    assert mav.seq == 1


@pytest.mark.parametrize("c", CODECS)
def test_constructors_build_what_the_classes_build(c):
    rng = random.Random(9)
    for cls in mavlink.mavlink_map.values():
        make = c.constructor(cls)
        for _ in range(2):
            ref = _random_message(cls, rng)
            args = [getattr(ref, n) if cls.fieldtypes[i] != "char" else getattr(ref, "_" + n + "_raw")
                    for i, n in enumerate(cls.fieldnames)]
            got = make(*args)
            assert type(got) is cls
            assert {k: v for k, v in vars(got).items() if k != "_header"} == \
                {k: v for k, v in vars(ref).items() if k != "_header"}
            assert got.get_msgId() == cls.id and got.get_type() == cls.msgname
            mav_a, mav_b = mavlink.MAVLink(None, 1, 1), mavlink.MAVLink(None, 1, 1)
            assert c.pack(got, mav_a) == ref.pack(mav_b)
    odo = c.constructor(mavlink.MAVLink_odometry_message)
    short = odo(1, 1, 8, 0.0, 0.0, 0.0, [1.0, 0, 0, 0], 0, 0, 0, 0, 0, 0, [0.0] * 21, [0.0] * 21)
    assert (short.reset_counter, short.estimator_type, short.quality) == (0, 0, 0)  # extension defaults
