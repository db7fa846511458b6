"""The receive/dispatch core of the MAVLink session (MAVSDK's ``System`` connection and message handler).

:class:`MavlinkCore` owns the byte transport, the codec and frame parser, the tlog, the counters and the
vehicle status: it reads, decodes, locks onto the autopilot, tracks its HEARTBEAT and landed state, sends our
HEARTBEAT at 1 Hz, and hands every other message of the locked vehicle to the parts that subscribed to its
id (:meth:`subscribe`). The parts' own timers (the held setpoint) run with ours once a vehicle is locked
(:meth:`add_timer`); what
they do on each turn of a blocking wait (answer a new state) is a wait hook (:meth:`add_wait_hook`).

This is the only module of the session that imports the byte layer (transport, URL, framing, tlog).
"""

from __future__ import annotations

import contextlib
import threading
import time
from typing import Callable, Protocol

from pymavlink.dialects.v20 import common as mavlink

from mavio import FrameParser, LinkUrl, TlogWriter, Transport, open_transport, parse_url
from mavio.codec import pack
from .errors import LinkError, VehicleTimeout
from .px4 import VehicleStatus
from .stats import LinkStats

DEFAULT_SYSTEM_ID = 245  # an offboard computer's own system id (not the vehicle's 1, not a GCS's 255)
DEFAULT_COMPONENT_ID = mavlink.MAV_COMP_ID_ONBOARD_COMPUTER  # 191
MAX_DRAIN_READS = 64  # reads without waiting in one go: a flood must not starve the caller

Handler = Callable[[object, int], None]  # (pymavlink message, arrival time.perf_counter_ns())


class Timer(Protocol):
    """A part's periodic job, run by the core between reads (and by the keepalive thread) once a vehicle is
    locked: ``run_due(now)`` when ``now >= due_s``."""

    due_s: float  # time.monotonic() when it is due next (math.inf: never); an attribute: read every pump

    def run_due(self, now: float) -> None: ...


def open_url(url: str | LinkUrl, transport_options: dict | None = None) -> Transport:
    """Parse ``url`` and open its byte transport."""
    parsed = parse_url(url) if isinstance(url, str) else url
    return open_transport(parsed, **(transport_options or {}))


class MavlinkCore:
    """Transport + parser + vehicle lock-on + HEARTBEAT, and the dispatch of messages to the parts."""

    def __init__(self, transport: Transport, *, system_id: int = DEFAULT_SYSTEM_ID,
                 component_id: int = DEFAULT_COMPONENT_ID, tlog=None, target_system: int | None = None,
                 heartbeat_period_s: float = 1.0):
        self.transport = transport
        self.url = transport.url.text
        self.stats = LinkStats()
        self.vehicle = VehicleStatus()
        self.target_system = target_system
        self.heartbeat_period_s = heartbeat_period_s
        self._mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self._mav.robust_parsing = True
        self._parser = FrameParser(self.stats)
        self._tlog = TlogWriter(tlog) if isinstance(tlog, (str, bytes)) or hasattr(tlog, "__fspath__") else tlog
        self._write_lock = threading.Lock()
        self._timer_lock = threading.Lock()
        self._handlers: dict[int, tuple[Handler, ...]] = {
            mavlink.MAVLINK_MSG_ID_HEARTBEAT: (self._on_heartbeat,),
            mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: (self._on_extended_sys_state,)}
        self._timers: tuple[Timer, ...] = ()
        self._wait_hooks: tuple[Callable[[], None], ...] = ()
        self._next_heartbeat_s = 0.0  # send the first one at once: a listening peer learns our address
        self._next_flush_s = time.monotonic() + 1.0

    @property
    def system_id(self) -> int:
        return self._mav.srcSystem

    @property
    def component_id(self) -> int:
        return self._mav.srcComponent

    @property
    def closed(self) -> bool:
        return self.transport.closed

    # ------------------------------------------------------------------ wiring the parts

    def subscribe(self, msg_id: int, handler: Handler) -> None:
        """Call ``handler(msg, arrival_ns)`` for each message ``msg_id`` of the locked vehicle."""
        self._handlers[msg_id] = self._handlers.get(msg_id, ()) + (handler,)

    def unsubscribe(self, msg_id: int, handler: Handler) -> None:
        rest = tuple(h for h in self._handlers.get(msg_id, ()) if h != handler)
        if rest:
            self._handlers[msg_id] = rest
        else:
            self._handlers.pop(msg_id, None)

    def add_timer(self, timer: Timer) -> None:
        self._timers += (timer,)

    def add_wait_hook(self, hook: Callable[[], None]) -> None:
        """Run ``hook()`` on every turn of :meth:`wait_for` (before it reads again)."""
        self._wait_hooks += (hook,)

    # ------------------------------------------------------------------ receiving

    def pump(self, timeout_s: float = 0.0) -> None:
        """Read once (waiting up to ``timeout_s``, cut short by the next timer), process, run timers."""
        now = time.monotonic()
        self.run_timers(now)
        wait = min(timeout_s, max(0.0, self._next_timer_s() - now))
        data = self.transport.read(wait)
        if data:
            self._receive(data, time.perf_counter_ns())
        self.run_timers(time.monotonic())

    def receive_queued(self, stop: Callable[[], bool] | None = None) -> None:
        """Process what is queued without waiting (at most :data:`MAX_DRAIN_READS` reads), up to ``stop()``."""
        read = self.transport.read
        for _ in range(MAX_DRAIN_READS):
            data = read(0.0)
            if not data:
                return
            self._receive(data, time.perf_counter_ns())
            if stop is not None and stop():
                return

    def wait_for(self, predicate: Callable[[], bool], timeout_s: float) -> bool:
        """Pump until ``predicate()`` or timeout, running the wait hooks on every turn."""
        deadline = time.monotonic() + timeout_s
        while True:
            if predicate():
                return True
            for hook in self._wait_hooks:
                hook()
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return predicate()
            self.pump(min(remaining, 0.05))

    def _receive(self, data: bytes, arrival_ns: int) -> None:
        self.stats.bytes_in += len(data)
        msgs = self._parser.feed(data, self.transport.datagram)
        if self._tlog is not None and msgs:
            with self._write_lock:
                for msg in msgs:
                    self._tlog.write(msg.get_msgbuf())
                self.stats.tlog_frames += len(msgs)
        for msg in msgs:
            self._dispatch(msg, arrival_ns)

    def _dispatch(self, msg, arrival_ns: int) -> None:
        v = self.vehicle
        src_sys, src_comp = msg.get_srcSystem(), msg.get_srcComponent()
        if v.system_id is None:
            if not self._lock_candidate(msg, src_sys):
                self.stats.foreign_frames += 1
                return
            v.system_id, v.component_id = src_sys, src_comp
            self.transport.pin_peer()
            self._next_heartbeat_s = 0.0  # introduce ourselves at once (a listening side had no peer before)
        elif src_sys != v.system_id or src_comp != v.component_id:
            self.stats.foreign_frames += 1
            return
        # msg.get_msgId(), not msg.id: some messages (HIGHRES_IMU) have a field named "id"
        for handler in self._handlers.get(msg.get_msgId(), ()):
            handler(msg, arrival_ns)

    def _lock_candidate(self, msg, src_sys: int) -> bool:
        """An autopilot's HEARTBEAT: from component AUTOPILOT1 (as MAVSDK's ``is_autopilot``: a camera, gimbal or
        radio of the same system that fills in its autopilot field must not be mistaken for it), not a ground
        station's or a companion computer's, from ``target_system`` when one is given."""
        return (msg.get_msgId() == mavlink.MAVLINK_MSG_ID_HEARTBEAT
                and msg.get_srcComponent() == mavlink.MAV_COMP_ID_AUTOPILOT1
                and msg.autopilot != mavlink.MAV_AUTOPILOT_INVALID
                and msg.type not in (mavlink.MAV_TYPE_GCS, mavlink.MAV_TYPE_ONBOARD_CONTROLLER)
                and (self.target_system is None or src_sys == self.target_system))

    def _on_heartbeat(self, msg, arrival_ns: int) -> None:
        v = self.vehicle
        v.mav_type, v.autopilot, v.base_mode = msg.type, msg.autopilot, msg.base_mode
        v.custom_mode, v.system_status = msg.custom_mode, msg.system_status
        v.heartbeats += 1
        v.last_heartbeat_s = time.monotonic()
        self.stats.heartbeats_in += 1

    def _on_extended_sys_state(self, msg, arrival_ns: int) -> None:
        self.vehicle.landed_state = msg.landed_state

    # ------------------------------------------------------------------ the vehicle

    def connect(self, timeout_s: float = 10.0) -> VehicleStatus:
        """Wait for an autopilot's HEARTBEAT and lock onto its system/component (others are ignored from then
        on). Raises :class:`VehicleTimeout` naming the URL."""
        if not self.wait_for(lambda: self.vehicle.heartbeats > 0, timeout_s):
            n = self.stats.foreign_frames
            heard = f"{n} frames from non-autopilot systems" if n else "no MAVLink frame received"
            raise VehicleTimeout(self.url, timeout_s, f"{self.transport.describe()}; {heard}")
        return self.vehicle

    def require_vehicle(self) -> None:
        if not self.vehicle.locked:
            raise LinkError(f"{self.url}: not connected to a vehicle yet (call connect())")

    def wait_heartbeat(self, timeout_s: float = 3.0) -> bool:
        """Pump until the next vehicle HEARTBEAT (True) or timeout (False)."""
        n = self.vehicle.heartbeats
        return self.wait_for(lambda: self.vehicle.heartbeats > n, timeout_s)

    # ------------------------------------------------------------------ sending

    def send_message(self, msg) -> None:
        """Encode (MAVLink 2, our system/component id, the next sequence number: :func:`mavio.codec.pack`) and send
        one message; log it to the tlog."""
        with self._write_lock:
            buf = pack(msg, self._mav)
            self.transport.write(buf)
            if self._tlog is not None:
                self._tlog.write(buf)
                self.stats.tlog_frames += 1
            self.stats.frames_out += 1
            self.stats.bytes_out += len(buf)

    def send_heartbeat(self) -> None:
        self.send_message(mavlink.MAVLink_heartbeat_message(
            mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, mavlink.MAV_STATE_ACTIVE, 3))
        self.stats.heartbeats_out += 1

    # ------------------------------------------------------------------ timers

    def _next_timer_s(self) -> float:
        t = self._next_heartbeat_s
        if self.vehicle.system_id is not None:
            for timer in self._timers:
                if timer.due_s < t:
                    t = timer.due_s
        return t

    def run_timers(self, now: float) -> None:
        """Our HEARTBEAT, the parts' timers, the tlog flush (skipped if another thread is running them)."""
        if not self._timer_lock.acquire(blocking=False):
            return
        try:
            if now >= self._next_heartbeat_s:
                self.send_heartbeat()
                self._next_heartbeat_s = max(self._next_heartbeat_s + self.heartbeat_period_s, now)
            if self.vehicle.system_id is not None:
                for timer in self._timers:
                    if now >= timer.due_s:
                        timer.run_due(now)
            if self._tlog is not None and now >= self._next_flush_s:
                with self._write_lock:
                    self._tlog.flush()
                self._next_flush_s = now + 1.0
        finally:
            self._timer_lock.release()

    @contextlib.contextmanager
    def keepalive(self, period_s: float = 0.02):
        """Run the timers (HEARTBEAT, held setpoint) from a helper thread while the caller blocks elsewhere."""
        stop = threading.Event()

        def run():
            while not stop.wait(period_s):
                with contextlib.suppress(LinkError, OSError):
                    self.run_timers(time.monotonic())

        thread = threading.Thread(target=run, name="mavlink-keepalive", daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def close(self) -> None:
        """Close the transport, then flush and close the tlog (errors suppressed: close is best effort)."""
        with contextlib.suppress(Exception):
            self.transport.close()
        if self._tlog is not None:
            with self._write_lock, contextlib.suppress(Exception):
                self._tlog.close()

