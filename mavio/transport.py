"""Byte transports: they move bytes and nothing else (STYLE example 8, as pymavlink's ``mavudp``/``mavtcp``).

Every transport has the same small interface, so what sits above it — the offboard ``Session``, the plant's
:class:`~.endpoint.Endpoint`, and the tlog replay used by offline protocol tests — never knows which one it
talks to:

* ``read(timeout_s) -> bytes`` — bytes that arrived, or ``b""`` when nothing arrived within ``timeout_s``
  (``0`` polls). A datagram transport (``datagram = True``) returns exactly one datagram per call, so the
  parser may treat the end of the returned bytes as a frame boundary.
* ``write(data)`` — send bytes (one MAVLink frame per call); what cannot be delivered is counted.
* ``fileno()`` for one ``select``/``poll`` loop over several transports, ``close()``, ``describe()``.
* ``connected`` (a peer to talk to), ``pin_peer()`` (UDP: keep the current partner for good), ``stats``
  (:class:`TransportStats`).

The family: :class:`~.udp.UdpTransport` (``udpin``/``udpout``), :class:`~.tcp.TcpTransport` (client),
:class:`~.tcp.TcpServerTransport` (``tcpin``), :class:`~.serial_tty.SerialTransport` and
:class:`~.tlog.TlogReplayTransport`; :func:`open_transport` opens the one a URL names (:mod:`.url`).
Errors while opening or using a transport raise :class:`~.errors.TransportError` naming the URL.
"""

from __future__ import annotations

import os
import select
import socket
import time
from dataclasses import dataclass, fields

from .errors import TransportError
from .url import LinkUrl, parse_url

MAX_READ = 65535  # bytes per read: the largest UDP datagram


@dataclass
class TransportStats:
    """What a transport counts (all monotonic): the events a caller may want to see. Bytes and frames are
    counted above it (the parser's :class:`~.framing.FrameStats`, a session's own counters)."""

    dropped_writes: int = 0  # writes that could not be delivered (no peer yet, buffer full, send error)
    foreign_datagrams: int = 0  # UDP: datagrams not from the partner, dropped (see udp.py)
    partners: int = 0  # UDP: partners latched (the first one, and each one that replaced a silent one)
    connects: int = 0  # TCP server: clients served
    disconnects: int = 0
    refused: int = 0  # TCP server: clients turned away while another one was connected

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


class Transport:
    """Base class: a byte pipe. Subclasses set ``datagram`` and implement ``read``/``write``/``fileno``."""

    datagram = False

    def __init__(self, url: LinkUrl):
        self.url = url
        self.closed = False
        self.stats = TransportStats()

    def read(self, timeout_s: float) -> bytes:  # pragma: no cover - interface
        raise NotImplementedError

    def write(self, data: bytes) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def fileno(self) -> int | None:
        return None

    @property
    def connected(self) -> bool:
        return True

    def close(self) -> None:
        self.closed = True

    def pin_peer(self) -> None:
        """Listening UDP: keep the current partner from now on, even through a silence. No-op elsewhere."""

    def describe(self) -> str:
        return str(self.url)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SocketTransport(Transport):
    """A transport over one socket (``sock``, set by the subclass): its address, its fd, closing it."""

    sock: socket.socket

    @property
    def local_address(self) -> tuple:
        """The address the socket is bound to (the port to give a peer when the URL said 0)."""
        return self.sock.getsockname()

    def fileno(self) -> int:
        return self.sock.fileno()

    def close(self) -> None:
        if not self.closed:
            super().close()
            self.sock.close()


def resolve(url: LinkUrl, stream: bool) -> tuple:
    """``(family, address)`` of the URL's host and port."""
    try:
        infos = socket.getaddrinfo(url.host, url.port, type=socket.SOCK_STREAM if stream else socket.SOCK_DGRAM)
    except OSError as exc:
        raise TransportError(f"{url.text}: cannot resolve host {url.host!r}: {exc}") from exc
    family, _, _, _, addr = infos[0]
    return family, addr


def is_loopback(addr) -> bool:
    return addr is not None and (addr[0].startswith("127.") or addr[0] == "::1")


def wait_readable(fd, timeout_s: float, url: LinkUrl) -> bool:
    """Sleep in ``select`` until ``fd`` is readable (True) or ``timeout_s`` passed (False)."""
    if timeout_s <= 0.0:
        return False
    try:
        ready, _, _ = select.select([fd], [], [], timeout_s)
    except (OSError, ValueError) as exc:
        raise TransportError(f"{url.text}: {exc}") from exc
    return bool(ready)


def send_all(sock: socket.socket, data: bytes, timeout_s: float) -> bool:
    """Send all of ``data`` on a non-blocking stream socket, waiting up to ``timeout_s`` for room in its
    buffer; False if it timed out (part of the frame may be gone). ``OSError`` passes through."""
    view = memoryview(data)
    deadline = None
    while view:
        try:
            view = view[sock.send(view):]
        except BlockingIOError:
            now = time.monotonic()
            deadline = deadline if deadline is not None else now + timeout_s
            if now >= deadline:
                return False
            select.select([], [sock], [], deadline - now)
    return True


spin_yield = getattr(os, "sched_yield", lambda: None)


def open_transport(url: LinkUrl | str, **options) -> Transport:
    """Open the transport a URL names (:mod:`.url`). ``options`` go to the transport (``spin_s`` for UDP,
    ``realtime`` for a tlog, ``write_timeout_s`` for TCP and serial, ``connect_timeout_s`` for a TCP client)."""
    if isinstance(url, str):
        url = parse_url(url)
    if url.kind in ("udpin", "udpout"):
        from .udp import UdpTransport

        return UdpTransport(url, **options)
    if url.kind == "tcpout":
        from .tcp import TcpTransport

        return TcpTransport(url, **options)
    if url.kind == "tcpin":
        from .tcp import TcpServerTransport

        return TcpServerTransport(url, **options)
    if url.kind == "serial":
        from .serial_tty import SerialTransport

        return SerialTransport(url, **options)
    if url.kind == "tlog":
        from .tlog import TlogReplayTransport

        return TlogReplayTransport(url, **options)
    raise TransportError(f"{url.text}: no transport for kind {url.kind!r}")  # pragma: no cover
