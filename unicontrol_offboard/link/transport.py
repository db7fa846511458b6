"""Byte transports: they move bytes and nothing else (STYLE example 8, as pymavlink's ``mavudp``/``mavtcp``).

Every transport has the same small interface, so the session above it — and the tlog replay used by offline
protocol tests — never knows which one it talks to:

* ``read(timeout_s) -> bytes`` — bytes that arrived, or ``b""`` when nothing arrived within ``timeout_s``
  (``0`` polls). A datagram transport (``datagram = True``) returns exactly one datagram per call, so the
  parser may treat the end of the returned bytes as a frame boundary.
* ``write(data)`` — send bytes (one MAVLink frame per call from the session).
* ``close()``, ``pin_peer()`` (listening UDP: stop following the sender of the latest datagram), ``describe()``.

Errors while opening or using a transport raise :class:`~.errors.TransportError` naming the URL.
"""

from __future__ import annotations

import os
import select
import socket
import time

from .errors import TransportError
from .url import LinkUrl, parse_url

_MAX_DATAGRAM = 65535


class Transport:
    """Base class: a byte pipe. Subclasses set ``datagram`` and implement ``read``/``write``/``close``."""

    datagram = False

    def __init__(self, url: LinkUrl):
        self.url = url
        self.closed = False
        self.dropped_writes = 0  # writes that could not be delivered (no peer yet, send error)

    def read(self, timeout_s: float) -> bytes:  # pragma: no cover - interface
        raise NotImplementedError

    def write(self, data: bytes) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def close(self) -> None:
        self.closed = True

    def pin_peer(self) -> None:
        """Listening transports: keep replying to the current peer from now on. No-op elsewhere."""

    def describe(self) -> str:
        return str(self.url)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _resolve(url: LinkUrl, host: str, port: int) -> tuple:
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM if url.kind != "tcp" else socket.SOCK_STREAM)
    except OSError as exc:
        raise TransportError(f"{url.text}: cannot resolve host {host!r}: {exc}") from exc
    family, _, _, _, addr = infos[0]
    return family, addr


class _SocketTransport(Transport):
    sock: socket.socket

    def fileno(self) -> int:
        return self.sock.fileno()

    def _wait_readable(self, timeout_s: float) -> bool:
        if timeout_s <= 0.0:
            return False
        try:
            ready, _, _ = select.select([self.sock], [], [], timeout_s)
        except (OSError, ValueError) as exc:
            raise TransportError(f"{self.url.text}: {exc}") from exc
        return bool(ready)

    def close(self) -> None:
        if not self.closed:
            super().close()
            self.sock.close()


_yield = getattr(os, "sched_yield", lambda: None)


def _loopback(addr) -> bool:
    return addr is not None and (addr[0].startswith("127.") or addr[0] == "::1")


class UdpTransport(_SocketTransport):
    """UDP, listening (``udpin``: reply to whoever sent the latest datagram) or sending (``udpout``).

    ``spin_s``: ``read`` busy-polls the socket for up to this long before it sleeps in ``select``. Waking a
    sleeping process costs tens of µs (~50 µs on a virtual machine, whose idle vCPU is descheduled); a lockstep
    simulation on this machine pays that twice per control period, while its answer comes within a few hundred
    µs. The poll yields the core (``sched_yield``) between tries, so on a busy machine — two simulations on two
    cores — it gives way to the processes that have work instead of burning their time. ``None`` (default):
    ``SPIN_S`` = 2 ms when the peer is on loopback (a simulator), none otherwise (a radio or a companion
    computer's network: the wire dominates, spinning would only burn a core); 0: never."""

    datagram = True
    SPIN_S = 0.002

    def __init__(self, url: LinkUrl, spin_s: float | None = None):
        super().__init__(url)
        self.listen = url.kind == "udpin"
        family, addr = _resolve(url, url.host, url.port)
        self.sock = socket.socket(family, socket.SOCK_DGRAM)
        try:
            if self.listen:
                self.sock.bind(addr)
                self.peer = None
            else:
                loopback = _loopback(addr)
                self.sock.bind((addr[0] if loopback else ("::" if family == socket.AF_INET6 else "0.0.0.0"), 0))
                self.peer = addr
        except OSError as exc:
            self.sock.close()
            raise TransportError(f"{url.text}: cannot bind UDP socket to {addr[0]}:{addr[1]}: {exc}") from exc
        self._pinned = not self.listen
        self._poller = select.poll()
        self._poller.register(self.sock, select.POLLIN)
        self.spin_s = spin_s
        self._spin = 0.0
        self._set_peer(self.peer)

    def _set_peer(self, addr) -> None:
        self.peer = addr
        if self.spin_s is not None:
            self._spin = self.spin_s
        else:
            near = _loopback(addr) or (self.listen and _loopback(self.sock.getsockname()))
            self._spin = self.SPIN_S if near else 0.0

    @property
    def local_address(self) -> tuple:
        return self.sock.getsockname()

    def read(self, timeout_s: float) -> bytes:
        data = self._recv() if self._poller.poll(0) else None  # (an empty poll is cheaper than a failed recv)
        if data is None and timeout_s > 0.0:
            spin = min(timeout_s, self._spin)
            if spin > 0.0:
                clock, pause, ready = time.perf_counter, _yield, self._poller.poll
                end = clock() + spin
                while clock() < end:
                    pause()  # let whatever else is runnable on this core go first (a busy machine: the peer)
                    if ready(0):  # (polling the socket does not take its receive lock, as recvfrom would)
                        data = self._recv()
                        if data is not None:
                            break
                timeout_s -= spin
            if data is None and timeout_s > 0.0 and self._wait_readable(timeout_s):
                data = self._recv()
        return b"" if data is None else data

    def _recv(self) -> bytes | None:
        try:
            data, addr = self.sock.recvfrom(_MAX_DATAGRAM, socket.MSG_DONTWAIT)
        except OSError:  # nothing queued (BlockingIOError), or e.g. an ICMP port unreachable reported on the socket
            return None
        if not self._pinned and addr != self.peer:
            self._set_peer(addr)
        return data

    def write(self, data: bytes) -> None:
        if self.peer is None:
            self.dropped_writes += 1
            return
        try:
            self.sock.sendto(data, self.peer)
        except OSError:
            self.dropped_writes += 1

    def pin_peer(self) -> None:
        if self.peer is not None:
            self._pinned = True

    def describe(self) -> str:
        host, port = self.local_address[:2]
        if self.listen:
            return f"{self.url} (listening on {host}:{port})"
        return f"{self.url} (from {host}:{port})"


class TcpTransport(_SocketTransport):
    """TCP client (PX4 SITL's and many telemetry bridges' server side is on the vehicle)."""

    def __init__(self, url: LinkUrl, connect_timeout_s: float = 5.0):
        super().__init__(url)
        _, addr = _resolve(url, url.host, url.port)
        try:
            self.sock = socket.create_connection(addr[:2], timeout=connect_timeout_s)
        except OSError as exc:
            raise TransportError(f"{url.text}: cannot connect to {addr[0]}:{addr[1]}: {exc}") from exc
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        # Non-blocking: with a Python socket timeout, recv(MSG_DONTWAIT) would still wait for data.
        self.sock.setblocking(False)
        self.write_timeout_s = connect_timeout_s

    def read(self, timeout_s: float) -> bytes:
        try:
            data = self.sock.recv(_MAX_DATAGRAM, socket.MSG_DONTWAIT)
        except BlockingIOError:
            if not self._wait_readable(timeout_s):
                return b""
            try:
                data = self.sock.recv(_MAX_DATAGRAM, socket.MSG_DONTWAIT)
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
        view = memoryview(data)
        deadline = time.monotonic() + self.write_timeout_s
        while view:
            try:
                view = view[self.sock.send(view):]
            except BlockingIOError:
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    raise TransportError(f"{self.url.text}: send timed out (peer not reading)") from None
                select.select([], [self.sock], [], remaining)
            except OSError as exc:
                raise TransportError(f"{self.url.text}: send failed: {exc}") from exc


def open_transport(url: LinkUrl | str, **options) -> Transport:
    """Open the transport a URL names. ``options`` go to the transport (e.g. ``realtime`` for a tlog)."""
    if isinstance(url, str):
        url = parse_url(url)
    if url.kind in ("udpin", "udpout"):
        return UdpTransport(url, **options)
    if url.kind == "tcp":
        return TcpTransport(url, **options)
    if url.kind == "serial":
        from .serial_tty import SerialTransport

        return SerialTransport(url)
    if url.kind == "tlog":
        from .tlog import TlogReplayTransport

        return TlogReplayTransport(url, **options)
    raise TransportError(f"{url.text}: no transport for kind {url.kind!r}")  # pragma: no cover
