"""Transports over real loopback sockets and a real pty pair; they move bytes, nothing else."""

import os
import select
import socket
import time
import tty

import pytest
from pymavlink.dialects.v20 import common as mavlink

from mavio import LinkUrlError, TransportError, open_transport, parse_url
from mavio.serial_tty import SerialTransport

TX = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)


def frame(custom_mode=0):
    """A valid MAVLink 2 frame (a listening UDP transport takes its partner only from one)."""
    return bytes(mavlink.MAVLink_heartbeat_message(2, 12, 0, custom_mode, 3, 3).pack(TX))


def _read_until(transport, n, timeout_s=2.0):
    data, deadline = b"", time.monotonic() + timeout_s
    while len(data) < n and time.monotonic() < deadline:
        data += transport.read(0.1)
    return data


def test_udp_listen_replies_to_sender():
    with open_transport("udp://127.0.0.1:0") as t:
        assert t.datagram and not t.connected
        assert t.read(0.0) == b""  # nothing yet, no blocking
        t.write(b"dropped")  # no peer known yet: counted, not sent
        assert t.stats.dropped_writes == 1
        peer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        peer.bind(("127.0.0.1", 0))
        peer.settimeout(2.0)
        one, two = frame(1), frame(2) + b"tail"
        peer.sendto(one, t.local_address)
        peer.sendto(two, t.local_address)
        assert _read_until(t, 3) == one  # one datagram per read
        assert _read_until(t, 3) == two  # from the partner: passed up whatever it holds
        assert t.connected and t.peer == peer.getsockname()
        t.write(b"reply")
        assert peer.recvfrom(100)[0] == b"reply"
        assert t.stats.foreign_datagrams == 0 and t.stats.partners == 1
        peer.close()


def test_udp_listen_pinned_peer_is_kept():
    with open_transport("udp://127.0.0.1:0", partner_silence_s=0.0) as t:
        a = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        b = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for s in (a, b):
            s.bind(("127.0.0.1", 0))
            s.settimeout(2.0)
        a.sendto(frame(1), t.local_address)
        assert _read_until(t, 1) == frame(1)
        t.pin_peer()  # for good: not even a silence lets another sender take over
        b.sendto(frame(2), t.local_address)
        assert t.read(0.2) == b""
        assert t.stats.foreign_datagrams == 1
        t.write(b"to-vehicle")
        assert a.recvfrom(100)[0] == b"to-vehicle"
        a.close()
        b.close()


def test_udp_default_binding_is_loopback():
    t = open_transport("udp://:0")
    try:
        assert t.local_address[0] == "127.0.0.1"
    finally:
        t.close()


def test_udpout_sends_to_target_and_reads_replies():
    server = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    server.bind(("127.0.0.1", 0))
    server.settimeout(2.0)
    with open_transport(f"udpout:127.0.0.1:{server.getsockname()[1]}") as t:
        t.write(b"hello")
        data, addr = server.recvfrom(100)
        assert data == b"hello"
        server.sendto(b"world", addr)  # from the destination: passed up even when it is not a frame
        assert _read_until(t, 5) == b"world"
    server.close()


def test_udp_bind_conflict_is_a_transport_error():
    with open_transport("udp://127.0.0.1:0") as t:
        port = t.local_address[1]
        with pytest.raises(TransportError, match=f"udp://127.0.0.1:{port}"):
            open_transport(f"udp://127.0.0.1:{port}")


def test_tcp_client_both_directions_and_peer_close():
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    with open_transport(f"tcp:127.0.0.1:{server.getsockname()[1]}") as t:
        assert not t.datagram
        conn, _ = server.accept()
        conn.settimeout(2.0)
        t.write(b"abc" * 1000)
        got = b""
        while len(got) < 3000:
            got += conn.recv(65536)
        assert got == b"abc" * 1000
        conn.sendall(b"xyz")
        assert _read_until(t, 3) == b"xyz"
        conn.close()
        with pytest.raises(TransportError, match="closed by the peer"):
            for _ in range(50):
                t.read(0.1)
    server.close()


def test_tcp_refused_names_url():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    with pytest.raises(TransportError, match=f"tcp:127.0.0.1:{port}"):
        open_transport(f"tcp:127.0.0.1:{port}")


@pytest.mark.parametrize("url, word", [
    ("serial:/dev/does-not-exist:921600", "cannot open"), ("serial:/dev/null:12345", "baud"),
    ("serial:/dev/null:fast", "baud"), ("tcpin:127.0.0.1:99999", "range"), ("bogus:1", "scheme"),
])
def test_url_and_device_errors_name_the_url(url, word):
    with pytest.raises((TransportError, LinkUrlError)) as err:
        open_transport(url)
    assert url in str(err.value) and word in str(err.value)


def test_serial_over_pty_pair():
    master, slave = os.openpty()
    try:
        tty.setraw(slave)
        path = os.ttyname(slave)
        with open_transport(f"serial:{path}:921600") as t:
            assert isinstance(t, SerialTransport)
            payload = bytes(range(256)) * 8  # every byte value: raw mode must not translate any
            t.write(payload)
            got, deadline = b"", time.monotonic() + 2.0
            while len(got) < len(payload) and time.monotonic() < deadline:
                if select.select([master], [], [], 0.1)[0]:
                    got += os.read(master, 65536)
            assert got == payload
            os.write(master, b"\x0d\x0a\x03\x11\xfd")
            assert _read_until(t, 5) == b"\x0d\x0a\x03\x11\xfd"
        with open_transport(f"{path}:57600") as t2:  # bare device form, another baud
            import termios
            assert termios.tcgetattr(t2.fileno())[4] == termios.B57600
    finally:
        os.close(master)
        os.close(slave)


def test_serial_missing_device_names_url():
    with pytest.raises(TransportError, match="/dev/does-not-exist"):
        open_transport("serial:/dev/does-not-exist:921600")


def test_serial_on_non_tty_is_refused(tmp_path):
    f = tmp_path / "plain"
    f.write_bytes(b"")
    with pytest.raises(TransportError, match="not a serial port"):
        SerialTransport(parse_url(f"serial:{f}:921600"))


@pytest.mark.parametrize("spin_s", [None, 0.0, 0.001])
def test_udp_read_gets_a_datagram_that_comes_during_or_after_the_busy_poll(spin_s):
    """On loopback ``read`` polls first (``spin_s`` None: 2 ms), then sleeps in select: either way a datagram
    is delivered, an ICMP error from an earlier send is no datagram, and silence returns b""."""
    import threading

    t = open_transport("udpin:127.0.0.1:0", spin_s=spin_s)
    peer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        addr = t.local_address
        for delay_s in (0.0, 0.0005, 0.02):  # within the poll window, and well after it
            timer = threading.Timer(delay_s, lambda: peer.sendto(frame(), addr))
            timer.start()
            assert t.read(2.0) == frame()
            timer.join()
        assert t.read(0.0) == b"" and t.read(0.01) == b""
        t.write(b"x")  # the peer's address is pinned to `peer`; close it: the next send draws an ICMP error
        peer.close()
        t.write(b"x")
        assert t.read(0.01) == b""
    finally:
        t.close()
        peer.close()
