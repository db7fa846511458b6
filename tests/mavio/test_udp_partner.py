"""The UDP partner policy over real loopback sockets: a partner only from a valid MAVLink 2 frame, never
stolen by garbage or by frames from another address (dropped and counted), replaced only after its silence;
``udpout`` pinned to its destination from the start."""

import socket
import struct
import time

from pymavlink.dialects.v20 import common as mavlink

from mavio import open_transport

TX = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)


def frame():
    return bytes(mavlink.MAVLink_heartbeat_message(2, 12, 0, 0, 3, 3).pack(TX))


def bad_crc():
    b = bytearray(frame())
    b[-1] ^= 0xFF
    return bytes(b)


def unknown_id():
    b = bytearray(frame())
    b[7:10] = struct.pack("<I", 0x7F1234)[:3]  # an id the dialect does not know (its CRC cannot be checked)
    return bytes(b)


def sock():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(2.0)
    return s


def reads(t, n=4, timeout_s=0.03):
    return [d for d in (t.read(timeout_s) for _ in range(n)) if d]


def test_garbage_never_makes_a_partner_a_valid_frame_does_and_others_cannot_steal_it():
    with open_transport("udpin:127.0.0.1:0") as t:
        a, b = sock(), sock()
        addr = t.local_address
        for junk in (b"garbage", bad_crc(), unknown_id(), frame()[:-3]):
            a.sendto(junk, addr)
        assert reads(t) == [] and t.peer is None  # dropped, counted, no partner
        assert t.stats.foreign_datagrams == 4 and t.stats.partners == 0
        a.sendto(frame() + b"junk after", addr)  # a valid frame first: its sender is the partner
        assert reads(t) == [frame() + b"junk after"] and t.peer == a.getsockname()
        a.sendto(b"partner's garbage", addr)  # the partner's bytes go up (the parser counts what is bad)
        b.sendto(b"garbage", addr)
        b.sendto(frame(), addr)  # a valid frame from another address: dropped
        assert reads(t) == [b"partner's garbage"]
        assert t.peer == a.getsockname() and t.stats.foreign_datagrams == 6 and t.stats.partners == 1
        t.write(b"to the partner")
        assert a.recvfrom(100)[0] == b"to the partner"
        for _ in range(3):
            b.sendto(frame(), addr)
        a.sendto(b"behind them", addr)
        time.sleep(0.05)
        assert t.read(0.0) == b"behind them"  # one read: the dropped ones do not hide the partner's datagram
        a.close()
        b.close()


def test_a_silent_partner_is_replaced_by_the_next_valid_frame_only():
    with open_transport("udpin:127.0.0.1:0", partner_silence_s=0.2) as t:
        a, b = sock(), sock()
        addr = t.local_address
        a.sendto(frame(), addr)
        assert reads(t, 2) == [frame()]
        b.sendto(frame(), addr)
        assert reads(t, 2) == [] and t.peer == a.getsockname()  # a was heard just now
        time.sleep(0.3)  # a falls silent
        b.sendto(b"garbage", addr)
        assert reads(t, 2) == [] and t.peer == a.getsockname()  # garbage does not take over
        b.sendto(frame(), addr)
        assert reads(t, 2) == [frame()] and t.peer == b.getsockname()
        assert t.stats.partners == 2 and t.stats.foreign_datagrams == 2
        a.close()
        b.close()


def test_udpout_is_pinned_to_its_destination_from_the_start():
    dest, other = sock(), sock()
    with open_transport(f"udpout:127.0.0.1:{dest.getsockname()[1]}", partner_silence_s=0.0) as t:
        t.write(b"hello")
        data, here = dest.recvfrom(100)
        assert data == b"hello"
        other.sendto(frame(), here)  # valid, but not from the destination
        assert reads(t, 3) == [] and t.stats.foreign_datagrams == 1
        dest.sendto(b"anything", here)
        assert reads(t, 3) == [b"anything"]
        assert t.peer == dest.getsockname() and t.stats.partners == 0
    dest.close()
    other.close()
