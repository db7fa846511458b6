"""TCP transports: a client (``tcp:``/``tcpout:``) and a server with one client at a time (``tcpin:``).

A client's connection is its whole link: a peer that closes it, or a send that cannot get through within
``write_timeout_s``, raises :class:`~.errors.TransportError`. A server outlives its clients (PX4 SITL's
``simulator_mavlink`` connects to the plant's, and reconnects when PX4 restarts): a client that leaves is
counted and the server listens again; ``stats.connects`` tells a caller that a new one came.
"""

from __future__ import annotations

import select
import socket

from .errors import TransportError
from .transport import MAX_READ, SocketTransport, resolve, send_all, wait_readable
from .url import LinkUrl


def _nodelay(sock: socket.socket) -> None:
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    sock.setblocking(False)  # with a Python socket timeout, recv(MSG_DONTWAIT) would still wait for data


class TcpTransport(SocketTransport):
    """TCP client (PX4 SITL's and many telemetry bridges' server side is on the vehicle)."""

    def __init__(self, url: LinkUrl, connect_timeout_s: float = 5.0, write_timeout_s: float | None = None):
        super().__init__(url)
        _, addr = resolve(url, stream=True)
        try:
            self.sock = socket.create_connection(addr[:2], timeout=connect_timeout_s)
        except OSError as exc:
            raise TransportError(f"{url.text}: cannot connect to {addr[0]}:{addr[1]}: {exc}") from exc
        _nodelay(self.sock)
        self.write_timeout_s = connect_timeout_s if write_timeout_s is None else write_timeout_s

    def read(self, timeout_s: float) -> bytes:
        try:
            data = self.sock.recv(MAX_READ, socket.MSG_DONTWAIT)
        except BlockingIOError:
            if not wait_readable(self.sock, timeout_s, self.url):
                return b""
            try:
                data = self.sock.recv(MAX_READ, socket.MSG_DONTWAIT)
            except BlockingIOError:
                return b""
            except OSError as exc:
                raise TransportError(f"{self.url.text}: {exc}") from exc
        except OSError as exc:
            raise TransportError(f"{self.url.text}: {exc}") from exc
        if not data:
            raise TransportError(f"{self.url.text}: connection closed by the peer")
        return data

    def write(self, data: bytes) -> None:
        try:
            sent = send_all(self.sock, data, self.write_timeout_s)
        except OSError as exc:
            raise TransportError(f"{self.url.text}: send failed: {exc}") from exc
        if not sent:
            self.stats.dropped_writes += 1
            raise TransportError(f"{self.url.text}: send timed out (peer not reading)")


class TcpServerTransport(SocketTransport):
    """TCP server (``sock`` is the listener) serving one client at a time. While a client is connected, any
    other that connects is accepted and closed at once (``stats.refused``): the link keeps its client. When
    the client leaves (it closes, or the connection breaks) the server listens again and serves the next one
    to connect."""

    def __init__(self, url: LinkUrl, write_timeout_s: float = 1.0):
        super().__init__(url)
        family, addr = resolve(url, stream=True)
        self.sock = socket.socket(family, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self.sock.bind(addr)
        except OSError as exc:
            self.sock.close()
            raise TransportError(f"{url.text}: cannot bind TCP server to {addr[0]}:{addr[1]}: {exc}") from exc
        self.sock.listen(4)
        self.sock.setblocking(False)
        self._pending = select.poll()  # is a client knocking? (one poll(0), cheaper than a failed accept)
        self._pending.register(self.sock, select.POLLIN)
        self.write_timeout_s = write_timeout_s
        self._client: socket.socket | None = None
        self.peer: tuple | None = None

    @property
    def connected(self) -> bool:
        return self._client is not None

    def fileno(self) -> int:
        """The client's socket while one is connected, otherwise the listener's (it changes: ask again)."""
        return self._client.fileno() if self._client is not None else self.sock.fileno()

    def _accept(self) -> None:
        """Serve a knocking client if there is none, turn it away if there is one."""
        while self._pending.poll(0):
            try:
                client, addr = self.sock.accept()
            except OSError:
                return
            if self._client is not None:
                client.close()
                self.stats.refused += 1
                continue
            _nodelay(client)
            self._client, self.peer = client, addr
            self.stats.connects += 1

    def _drop(self) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None
            self.stats.disconnects += 1

    def read(self, timeout_s: float) -> bytes:
        if self._client is None:
            self._accept()
            if self._client is None and wait_readable(self.sock, timeout_s, self.url):
                self._accept()
            return b""
        client = self._client
        try:
            data = client.recv(MAX_READ, socket.MSG_DONTWAIT)
        except BlockingIOError:
            self._accept()  # nothing to read: a moment to turn away a second client
            if not wait_readable(client, timeout_s, self.url):
                return b""
            try:
                data = client.recv(MAX_READ, socket.MSG_DONTWAIT)
            except BlockingIOError:
                return b""
            except OSError:
                data = b""
        except OSError:
            data = b""
        if not data:  # orderly shutdown or a broken connection: listen again
            self._drop()
            return b""
        return data

    def write(self, data: bytes) -> None:
        """Send to the client (waiting up to ``write_timeout_s`` for room); without one, or when it cannot get
        through, the frame is dropped and counted. A broken connection drops the client."""
        client = self._client
        try:
            sent = client is not None and send_all(client, data, self.write_timeout_s)
        except OSError:
            sent = False
            self._drop()
        if not sent:
            self.stats.dropped_writes += 1

    def describe(self) -> str:
        host, port = self.local_address[:2]
        client = f"client {self.peer[0]}:{self.peer[1]}" if self._client is not None else "no client"
        return f"{self.url} (serving on {host}:{port}, {client})"

    def close(self) -> None:
        self._drop()
        super().close()
