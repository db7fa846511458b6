"""The TCP server transport (``tcpin:``) over real loopback sockets: one client at a time, others turned away
while it is connected, the next one served once it has left."""

import socket
import time

import pytest

from mavio import TransportError, open_transport


def _read_until(t, n, timeout_s=2.0):
    data, deadline = b"", time.monotonic() + timeout_s
    while len(data) < n and time.monotonic() < deadline:
        data += t.read(0.05)
    return data


def _connect(port):
    c = socket.create_connection(("127.0.0.1", port), timeout=2.0)
    c.settimeout(2.0)
    return c


def _closed_by_server(c, timeout_s=2.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if c.recv(100) == b"":
                return True
        except ConnectionResetError:
            return True
        except socket.timeout:
            pass
    return False


def test_one_client_at_a_time_others_refused_while_it_is_connected():
    with open_transport("tcpin:127.0.0.1:0") as t:
        assert not t.datagram and not t.connected
        port = t.local_address[1]
        assert port > 0  # port 0: a free one
        t.write(b"nobody")
        assert t.stats.dropped_writes == 1
        listener = t.fileno()
        first = _connect(port)
        assert t.read(0.5) == b"" and t.connected  # accepted
        assert t.fileno() != listener  # select on the client's socket now
        first.sendall(b"abc")
        assert _read_until(t, 3) == b"abc"
        second = _connect(port)  # the kernel accepts it; the transport turns it away
        for _ in range(20):
            t.read(0.02)
        assert _closed_by_server(second)
        assert t.stats.refused == 1 and t.stats.connects == 1
        t.write(b"still yours")
        assert first.recv(100) == b"still yours"
        second.close()
        first.close()
        assert _read_until(t, 1, timeout_s=0.5) == b""  # it left: the server listens again
        assert not t.connected and t.stats.disconnects == 1
        third = _connect(port)
        t.read(0.5)
        third.sendall(b"xyz")
        assert _read_until(t, 3) == b"xyz"
        assert t.stats.connects == 2 and t.peer == third.getsockname()
        third.close()


def test_bind_conflict_names_the_url():
    with open_transport("tcpin:127.0.0.1:0") as t:
        url = f"tcpin:127.0.0.1:{t.local_address[1]}"
        with pytest.raises(TransportError, match=url):
            open_transport(url)
