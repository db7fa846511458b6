"""Byte transports for the plant's MAVLink links: TCP server (PX4 SITL connects as client), UDP and serial.

Transports only move bytes (STYLE example 8, pymavlink ``mavfile``): framing, parsing and protocol
state live in :mod:`plant.link`. Every transport is non-blocking and exposes ``fileno()`` so one
``select`` loop can serve them all.

URLs (``open_transport``):

- ``tcp:HOST:PORT`` — TCP **server** on HOST:PORT, as PX4's ``simulator_mavlink`` expects (PX4
  connects as client; port 4560 + instance by convention). Port 0 binds a free port (``local_port``).
- ``udpout:HOST:PORT`` — sends to HOST:PORT from a socket bound to ``bind_host`` (127.0.0.1) on a free
  port, and answers whoever writes to that socket (the peer address is learned from each datagram),
  like PX4 SITL towards MAVSDK's ``udpin://0.0.0.0:14540``.
- ``udpin:HOST:PORT`` — binds HOST:PORT (0 = a free port) and answers the last sender; nothing is
  sent before the first datagram arrives.
- ``serial:DEVICE:BAUD`` — a serial device (or a pseudo-terminal) in raw mode.
"""

from __future__ import annotations

import errno
import os
import select
import socket
import termios
import tty
from dataclasses import dataclass


class TransportError(ValueError):
    """A malformed transport URL or a device that cannot be opened; the message names the URL."""


@dataclass
class TransportStats:
    bytes_in: int = 0
    bytes_out: int = 0
    datagrams_in: int = 0
    write_errors: int = 0
    connects: int = 0
    disconnects: int = 0


class Transport:
    """Common interface: ``read() -> list[bytes]`` (one chunk per datagram for UDP), ``write(bytes)``."""

    url = ""
    datagram = False  # True: each read chunk is a whole datagram (a partial frame at its end is lost)

    def __init__(self) -> None:
        self.stats = TransportStats()

    def fileno(self) -> int:
        raise NotImplementedError

    def read(self) -> list[bytes]:
        raise NotImplementedError

    def write(self, data: bytes) -> None:
        raise NotImplementedError

    @property
    def connected(self) -> bool:
        return True

    def describe(self) -> str:
        return self.url

    def close(self) -> None:
        pass


class TcpServerTransport(Transport):
    """TCP server accepting one client at a time (a new client replaces the old one)."""

    def __init__(self, host: str, port: int):
        super().__init__()
        self._listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self._listener.bind((host, port))
        except OSError as e:
            self._listener.close()
            raise TransportError(f"tcp:{host}:{port}: cannot bind: {e}") from e
        self._listener.listen(1)
        self._listener.setblocking(False)
        self.host, self.local_port = host, self._listener.getsockname()[1]
        self.url = f"tcp:{host}:{self.local_port}"
        self._client: socket.socket | None = None
        self.peer: tuple[str, int] | None = None

    @property
    def connected(self) -> bool:
        return self._client is not None

    def fileno(self) -> int:
        return self._client.fileno() if self._client is not None else self._listener.fileno()

    def _accept(self) -> None:
        try:
            client, addr = self._listener.accept()
        except BlockingIOError:
            return
        if self._client is not None:
            self._drop()
        client.setblocking(False)
        client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._client, self.peer = client, addr
        self.stats.connects += 1

    def _drop(self) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None
            self.stats.disconnects += 1

    def read(self) -> list[bytes]:
        if self._client is None:
            self._accept()
            return []
        chunks = []
        while True:
            try:
                data = self._client.recv(65536)
            except BlockingIOError:
                break
            except OSError:
                self._drop()
                break
            if not data:  # orderly shutdown by the peer: listen again
                self._drop()
                break
            self.stats.bytes_in += len(data)
            chunks.append(data)
        return chunks

    def write(self, data: bytes) -> None:
        if self._client is None:
            return
        try:
            self._client.sendall(data)
            self.stats.bytes_out += len(data)
        except BlockingIOError:
            self.stats.write_errors += 1  # peer not reading: drop rather than block the simulation
        except OSError:
            self.stats.write_errors += 1
            self._drop()

    def close(self) -> None:
        self._drop()
        self._listener.close()


class UdpTransport(Transport):
    """UDP endpoint that answers whoever writes to it; ``remote`` is the initial destination or None."""

    datagram = True

    def __init__(self, bind_host: str, bind_port: int, remote: tuple[str, int] | None, url: str):
        super().__init__()
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._sock.bind((bind_host, bind_port))
        except OSError as e:
            self._sock.close()
            raise TransportError(f"{url}: cannot bind {bind_host}:{bind_port}: {e}") from e
        self._sock.setblocking(False)
        self._poller = select.poll()
        self._poller.register(self._sock, select.POLLIN)
        self.local_port = self._sock.getsockname()[1]
        self.bind_host = bind_host
        self.remote = remote
        self.url = url

    @property
    def connected(self) -> bool:
        return self.remote is not None

    def fileno(self) -> int:
        return self._sock.fileno()

    def read(self) -> list[bytes]:
        chunks = []
        ready = self._poller.poll
        while ready(0):  # (an empty poll costs less than a failed recvfrom and its exception)
            try:
                data, addr = self._sock.recvfrom(65536)
            except BlockingIOError:
                break
            except ConnectionRefusedError:  # ICMP port unreachable from an earlier send: nobody listens yet
                continue
            except OSError:
                break
            self.remote = addr
            self.stats.bytes_in += len(data)
            self.stats.datagrams_in += 1
            chunks.append(data)
        return chunks

    def write(self, data: bytes) -> None:
        if self.remote is None:
            return
        try:
            self._sock.sendto(data, self.remote)
            self.stats.bytes_out += len(data)
        except OSError:
            self.stats.write_errors += 1

    def describe(self) -> str:
        dest = f"{self.remote[0]}:{self.remote[1]}" if self.remote else "(waiting for a peer)"
        return f"{self.url} local={self.bind_host}:{self.local_port} peer={dest}"

    def close(self) -> None:
        self._sock.close()


_BAUDS = {b: getattr(termios, f"B{b}") for b in (9600, 19200, 38400, 57600, 115200, 230400, 460800,
                                                  500000, 576000, 921600, 1000000, 1500000, 2000000)
          if hasattr(termios, f"B{b}")}


class SerialTransport(Transport):
    """A serial device in raw 8N1 mode (works on a pseudo-terminal slave as on a USB CDC port)."""

    def __init__(self, device: str, baud: int):
        super().__init__()
        self.url = f"serial:{device}:{baud}"
        if baud not in _BAUDS:
            raise TransportError(f"{self.url}: unsupported baud rate {baud} (one of {sorted(_BAUDS)})")
        try:
            self._fd = os.open(device, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        except OSError as e:
            raise TransportError(f"{self.url}: cannot open: {e}") from e
        try:
            tty.setraw(self._fd)
            attrs = termios.tcgetattr(self._fd)
            attrs[4] = attrs[5] = _BAUDS[baud]
            termios.tcsetattr(self._fd, termios.TCSANOW, attrs)
        except termios.error as e:
            os.close(self._fd)
            raise TransportError(f"{self.url}: not a terminal: {e}") from e

    def fileno(self) -> int:
        return self._fd

    def read(self) -> list[bytes]:
        chunks = []
        while True:
            try:
                data = os.read(self._fd, 65536)
            except BlockingIOError:
                break
            except OSError as e:
                if e.errno in (errno.EAGAIN, errno.EIO):  # EIO: pty master closed
                    break
                raise
            if not data:
                break
            self.stats.bytes_in += len(data)
            chunks.append(data)
        return chunks

    def write(self, data: bytes) -> None:
        view = memoryview(data)
        while view:
            try:
                n = os.write(self._fd, view)
            except BlockingIOError:
                self.stats.write_errors += 1  # output buffer full: drop the rest of this frame
                return
            except OSError:
                self.stats.write_errors += 1
                return
            self.stats.bytes_out += n
            view = view[n:]

    def close(self) -> None:
        try:
            os.close(self._fd)
        except OSError:
            pass


def _host_port(url: str, rest: str) -> tuple[str, int]:
    host, sep, port = rest.rpartition(":")
    if not sep or not host:
        raise TransportError(f"{url}: expected HOST:PORT")
    try:
        p = int(port)
    except ValueError:
        raise TransportError(f"{url}: port {port!r} is not an integer") from None
    if not 0 <= p <= 65535:
        raise TransportError(f"{url}: port {p} out of range 0..65535")
    return host, p


def open_transport(url: str, bind_host: str = "127.0.0.1") -> Transport:
    """Open a transport from its URL (see the module docstring); raises :class:`TransportError`."""
    scheme, sep, rest = url.partition(":")
    if not sep:
        raise TransportError(f"{url}: expected SCHEME:..., one of tcp, udpout, udpin, serial")
    if scheme == "tcp":
        return TcpServerTransport(*_host_port(url, rest))
    if scheme == "udpout":
        host, port = _host_port(url, rest)
        if port == 0:
            raise TransportError(f"{url}: udpout needs the destination port (the listener's)")
        return UdpTransport(bind_host, 0, (host, port), url)
    if scheme == "udpin":
        host, port = _host_port(url, rest)
        return UdpTransport(host, port, None, url)
    if scheme == "serial":
        device, sep, baud = rest.rpartition(":")
        if not sep or not device:
            raise TransportError(f"{url}: expected serial:DEVICE:BAUD")
        try:
            rate = int(baud)
        except ValueError:
            raise TransportError(f"{url}: baud {baud!r} is not an integer") from None
        return SerialTransport(device, rate)
    raise TransportError(f"{url}: unknown scheme {scheme!r} (tcp, udpout, udpin, serial)")
