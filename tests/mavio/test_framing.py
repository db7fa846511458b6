"""Bad frames from the wire are counted and dropped; good frames around them survive."""

import pytest
from pymavlink.dialects.v20 import common as mavlink

from mavio import FrameParser, FrameStats

TX = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)


def hb():
    return bytes(mavlink.MAVLink_heartbeat_message(2, 12, 0, 0, 3, 3).pack(TX))


def odo(x=1.0):
    nan21 = [float("nan")] + [0.0] * 20
    return bytes(mavlink.MAVLink_odometry_message(5, 1, 12, x, 2, 3, [1, 0, 0, 0], 0, 0, 0, 0, 0, 0,
                                                  nan21, nan21, 0, 0, 0).pack(TX))


def corrupt_crc(frame):
    b = bytearray(frame)
    b[-1] ^= 0xFF
    return bytes(b)


def unknown_id(frame):
    b = bytearray(frame)
    b[7], b[8], b[9] = 0x34, 0x12, 0x00  # msgid 0x1234 = 4660: not in common.xml
    return bytes(b)


def parser():
    stats = FrameStats()
    return FrameParser(stats), stats


def types(out):
    return [m.get_type() for m in out]


def test_good_frames_and_raw_bytes_returned():
    p, stats = parser()
    out = p.feed(hb() + odo(), datagram=True)
    assert types(out) == ["HEARTBEAT", "ODOMETRY"]
    assert out[1].x == 1.0
    assert bytes(out[0].get_msgbuf()) == hb() and bytes(out[1].get_msgbuf()) == odo()  # the frames, for a tlog
    assert stats.frames_in == 2 and stats.bad_frames == 0


def test_crc_error_counted_and_next_frame_kept():
    p, stats = parser()
    out = p.feed(corrupt_crc(odo()) + odo(7.0), datagram=True)
    assert types(out) == ["ODOMETRY"] and out[0].x == 7.0
    assert stats.crc_errors >= 1 and stats.bad_frames == 1


def test_truncated_datagram_does_not_eat_the_next_one():
    p, stats = parser()
    assert p.feed(odo()[:40], datagram=True) == []
    out = p.feed(hb(), datagram=True)
    assert types(out) == ["HEARTBEAT"]
    assert stats.truncated_frames >= 1 and stats.bad_frames == 1


def test_unknown_message_id_counted_and_dropped():
    p, stats = parser()
    out = p.feed(unknown_id(hb()) + hb(), datagram=True)
    assert types(out) == ["HEARTBEAT"]
    assert stats.unknown_ids == 1 and stats.bad_frames == 0


def test_junk_between_frames():
    p, stats = parser()
    out = p.feed(b"\x00\x01garbage" + hb() + b"\xff\xff", datagram=True)
    assert types(out) == ["HEARTBEAT"]
    assert stats.junk_bytes == 11 and stats.bad_frames == 2


def test_stream_split_anywhere_with_corruption():
    """On a byte stream (serial, TCP) frames arrive in pieces; a corrupted frame with a bogus length must
    not swallow the good frames that follow it."""
    p, stats = parser()
    bogus = bytearray(odo())
    bogus[1] = 250  # a length byte hit by noise: claims more bytes than the frame has
    wire = hb() + bytes(bogus) + odo(2.0) + hb() + odo(3.0)
    out = []
    for i in range(len(wire)):  # one byte at a time
        out += p.feed(wire[i:i + 1], datagram=False)
    assert types(out)[0] == "HEARTBEAT"
    assert [m.x for m in out if m.get_type() == "ODOMETRY"] == [2.0, 3.0]
    assert types(out).count("HEARTBEAT") == 2
    assert stats.bad_frames >= 1


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("datagram", [True, False])
def test_random_noise_never_raises(seed, datagram):
    import random
    rng = random.Random(seed)
    p, stats = parser()
    for _ in range(200):
        blob = bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 300)))
        if rng.random() < 0.3:
            blob = blob.replace(b"\x00", b"\xfd")  # lots of fake magic bytes
        p.feed(blob, datagram=datagram)
    out = []
    for _ in range(20):  # a stream may first have to complete a bogus frame the noise announced
        out += p.feed(hb(), datagram=datagram)
    assert types(out).count("HEARTBEAT") >= 19  # still in working order, nothing good lost
    assert stats.bad_frames > 0
