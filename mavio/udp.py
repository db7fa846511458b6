"""UDP transport, listening (``udpin``) or sending (``udpout``), with one partner.

**Partner policy** (both sides: the software Pixhawk and the offboard link). A UDP socket hears any process
that can reach its port; answering "whoever sent last" lets one stray or hostile datagram steal the link —
the real client stops receiving HEARTBEAT and its offboard stream is lost. PX4 latches the first sender it
hears on a UDP link and never re-learns it (``mavlink_receiver.cpp``, ``set_client_source_initialized``).
Here:

* ``udpout`` is pinned to its destination from the start.
* ``udpin`` has no partner until a datagram arrives that *begins with an intact MAVLink 2 frame of a known
  message* (CRC good, :func:`~.framing.starts_with_frame`); its sender becomes the partner. Garbage never
  makes a partner.
* Datagrams not from the partner — garbage before there is one, anything from another address after —
  are dropped before the parser sees them, and counted (``stats.foreign_datagrams``).
* A partner is replaced only after ``PARTNER_SILENCE_S`` = 3 s in which nothing came from it: then the next
  valid frame from another address takes over (``stats.partners`` counts the latches). 3 s is three missed
  HEARTBEATs (MAVLink components send them at 1 Hz), so a live partner — whose HEARTBEATs and setpoints
  keep coming — is never replaced, while a client restarted on a new ephemeral port is heard within 3 s.
  It is also longer than the offboard-loss timeout (COM_OF_LOSS_T, 1 s by default): by the time another
  sender can take over, the vehicle has already left OFFBOARD for its failsafe.
* ``pin_peer()`` makes the current partner permanent (the offboard session does so once it has locked onto
  the vehicle's HEARTBEAT).

``spin_s``: ``read`` busy-polls the socket for up to this long before it sleeps in ``select``. Waking a
sleeping process costs tens of µs (~50 µs on a virtual machine, whose idle vCPU is descheduled); a lockstep
simulation pays that twice per control period, while its answer comes within a few hundred µs. The poll
yields the core (``sched_yield``) between tries, so on a busy machine it gives way to the processes that
have work. ``None`` (default): ``SPIN_S`` = 2 ms when the partner is on loopback (a simulator), none otherwise
(a radio or a companion computer's network: the wire dominates, spinning would only burn a core); 0: never.
"""

from __future__ import annotations

import select
import socket
import time

from .errors import TransportError
from .framing import starts_with_frame
from .transport import MAX_READ, SocketTransport, is_loopback, resolve, spin_yield, wait_readable
from .url import LinkUrl

MAX_DROPS = 64  # foreign datagrams dropped per read before it returns (as if nothing had come)


class UdpTransport(SocketTransport):
    """UDP with one partner (module docstring): ``udpin`` latches it, ``udpout`` is pinned to it."""

    datagram = True
    SPIN_S = 0.002
    PARTNER_SILENCE_S = 3.0

    def __init__(self, url: LinkUrl, spin_s: float | None = None, partner_silence_s: float | None = None):
        super().__init__(url)
        self.listen = url.kind == "udpin"
        family, addr = resolve(url, stream=False)
        self.sock = socket.socket(family, socket.SOCK_DGRAM)
        try:
            if self.listen:
                self.sock.bind(addr)
            else:
                wildcard = "::" if family == socket.AF_INET6 else "0.0.0.0"
                self.sock.bind((addr[0] if is_loopback(addr) else wildcard, 0))
        except OSError as exc:
            self.sock.close()
            raise TransportError(f"{url.text}: cannot bind UDP socket to {addr[0]}:{addr[1]}: {exc}") from exc
        self.silence_s = self.PARTNER_SILENCE_S if partner_silence_s is None else partner_silence_s
        self._pinned = not self.listen
        self._heard_s = 0.0  # when the partner was last heard (listening side, until pinned)
        self._poller = select.poll()
        self._poller.register(self.sock, select.POLLIN)
        self.spin_s = spin_s
        self._spin = 0.0
        self.peer = None
        self._set_peer(None if self.listen else addr)

    def _set_peer(self, addr) -> None:
        self.peer = addr
        if self.spin_s is not None:
            self._spin = self.spin_s
        else:
            near = is_loopback(addr) or (self.listen and is_loopback(self.sock.getsockname()))
            self._spin = self.SPIN_S if near else 0.0

    @property
    def connected(self) -> bool:
        return self.peer is not None

    def read(self, timeout_s: float) -> bytes:
        data = self._recv() if self._poller.poll(0) else None  # (an empty poll is cheaper than a failed recv)
        if data is None and timeout_s > 0.0:
            spin = min(timeout_s, self._spin)
            if spin > 0.0:
                clock, pause, ready = time.perf_counter, spin_yield, self._poller.poll
                end = clock() + spin
                while clock() < end:
                    pause()  # let whatever else is runnable on this core go first (a busy machine: the peer)
                    if ready(0):  # (polling the socket does not take its receive lock, as recvfrom would)
                        data = self._recv()
                        if data is not None:
                            break
                timeout_s -= spin
            while data is None and timeout_s > 0.0:
                start = time.monotonic()
                if not wait_readable(self.sock, timeout_s, self.url):
                    break
                data = self._recv()
                timeout_s -= time.monotonic() - start
        return b"" if data is None else data

    def _recv(self) -> bytes | None:
        """The next datagram from the partner, or None (nothing queued, an ICMP error)."""
        try:
            data, addr = self.sock.recvfrom(MAX_READ, socket.MSG_DONTWAIT)
        except OSError:  # nothing queued (BlockingIOError), or e.g. an ICMP port unreachable on the socket
            return None
        if addr != self.peer:
            return self._not_from_partner(data, addr)
        if not self._pinned:
            self._heard_s = time.monotonic()
        return data

    def _not_from_partner(self, data, addr) -> bytes | None:
        """Take the sender as the partner (:meth:`_take_over`), or drop the datagram and read on to the next
        one from the partner — at most ``MAX_DROPS`` dropped per read, so that a flood cannot hold the reader."""
        for _ in range(MAX_DROPS):
            if self._take_over(addr, data):
                return data
            self.stats.foreign_datagrams += 1
            if not self._poller.poll(0):
                return None
            try:
                data, addr = self.sock.recvfrom(MAX_READ, socket.MSG_DONTWAIT)
            except OSError:
                return None
            if addr == self.peer:
                if not self._pinned:
                    self._heard_s = time.monotonic()
                return data
        return None

    def _take_over(self, addr, data) -> bool:
        """A datagram from an address that is not the partner's: may its sender become the partner?"""
        if self.peer is not None and (self._pinned or time.monotonic() - self._heard_s < self.silence_s):
            return False
        if not starts_with_frame(data):
            return False
        self._set_peer(addr)
        self._heard_s = time.monotonic()
        self.stats.partners += 1
        return True

    def write(self, data: bytes) -> None:
        if self.peer is None:
            self.stats.dropped_writes += 1
            return
        try:
            self.sock.sendto(data, self.peer)
        except OSError:
            self.stats.dropped_writes += 1

    def pin_peer(self) -> None:
        if self.peer is not None:
            self._pinned = True

    def describe(self) -> str:
        host, port = self.local_address[:2]
        partner = f"{self.peer[0]}:{self.peer[1]}" if self.peer else "none yet"
        if self.listen:
            return f"{self.url} (listening on {host}:{port}, partner {partner})"
        return f"{self.url} (from {host}:{port})"
