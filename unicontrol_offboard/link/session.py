"""The MAVLink session: one object that speaks the protocol over any :mod:`mavio` transport.

Single-threaded and event-driven: every blocking call (``connect``, ``wait_state``, commands, confirmations)
runs :meth:`Session.pump`, which reads the transport, decodes frames, locks onto the vehicle, tracks its
HEARTBEAT, collects COMMAND_ACKs, assembles states and runs the timers (our HEARTBEAT at 1 Hz; the held
actuator setpoint, re-sent when nothing was sent for one period). No thread touches the socket while the
control loop runs, so the loop's latency is one read, one decode and one send. For code that blocks
elsewhere (a confirmation prompt), ``with session.keepalive():`` runs the timers from a helper thread.

Typical use (the runner)::

    with Session.open("udp://:14540", tlog="flight.tlog") as link:
        link.connect(timeout_s=10)                  # HEARTBEAT, lock onto the autopilot
        link.request_streams(rate_hz=200)           # SET_MESSAGE_INTERVAL + rate check
        link.hold_setpoint(idle)                    # setpoint stream before offboard
        link.arm()
        link.start_offboard(idle)                   # DO_SET_MODE OFFBOARD, confirmed by HEARTBEAT
        link.hold_setpoint(None)                    # from now on the loop's own sends are the stream
        while flying:
            ev = link.wait_state(timeout_s=0.1)     # None: stream gap -> failsafe
            u = controller_and_allocation(ev.state)
            sent_ns = link.send_actuators(u)        # latency = sent_ns - ev.arrival_ns
    # close(): leave offboard (AUTO.LOITER), disarm if landed, close the tlog — also on exceptions/Ctrl-C
"""

from __future__ import annotations

import collections
import contextlib
import math
import threading
import time
from dataclasses import dataclass
from typing import Callable, Sequence

from pymavlink.dialects.v20 import common as mavlink

from ..control.types import State
from .actuators import N_CONTROLS, ActuatorOutput
from mavio import FrameParser, LinkUrl, TlogWriter, Transport, open_transport, parse_url
from mavio.codec import pack
from .errors import LinkError
from .procedures import Procedures
from .px4 import VehicleStatus
from .state import StateAssembler
from .stats import LinkStats

DEFAULT_SYSTEM_ID = 245  # an offboard computer's own system id (not the vehicle's 1, not a GCS's 255)
DEFAULT_COMPONENT_ID = mavlink.MAV_COMP_ID_ONBOARD_COMPUTER  # 191
_MAX_DRAIN_READS = 64


@dataclass(frozen=True, slots=True)
class VehicleText:
    """A STATUSTEXT from the vehicle: when it arrived (``time.monotonic``), MAV_SEVERITY (0 emergency … 7 debug)."""

    time_s: float
    severity: int
    text: str

    @property
    def severity_name(self) -> str:
        entry = mavlink.enums["MAV_SEVERITY"].get(self.severity)
        return entry.name.removeprefix("MAV_SEVERITY_") if entry is not None else str(self.severity)


@dataclass(frozen=True, slots=True)
class StateEvent:
    """A completed state, when its bytes arrived (``time.perf_counter_ns``) and which message completed it."""

    state: State
    arrival_ns: int
    source: str  # "ODOMETRY" or "ATTITUDE_QUATERNION"
    seq: int
    time_us: int  # the message's own timestamp in µs (vehicle clock)


class Session(Procedures, ActuatorOutput):
    """MAVLink 2 session with one vehicle. See the module docstring for the life cycle."""

    def __init__(self, transport: Transport, *, system_id: int = DEFAULT_SYSTEM_ID,
                 component_id: int = DEFAULT_COMPONENT_ID, tlog=None, target_system: int | None = None,
                 state_source: str = "auto", heartbeat_period_s: float = 1.0, latest_only: bool = True,
                 safe_controls: Sequence[float] | None = None, control_rate_hz: float | None = None):
        self.transport = transport
        self.url = transport.url.text
        self.stats = LinkStats()
        self.vehicle = VehicleStatus()
        self.target_system = target_system
        self.heartbeat_period_s = heartbeat_period_s
        self.latest_only = latest_only
        self.control_period_s = 1.0 / control_rate_hz if control_rate_hz else None  # see actuators.py
        self.safe_controls = tuple(safe_controls) if safe_controls is not None else (0.0,) * N_CONTROLS
        if len(self.safe_controls) != N_CONTROLS or not all(math.isfinite(c) for c in self.safe_controls):
            raise ValueError(f"safe_controls must be {N_CONTROLS} finite values")
        self._mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self._mav.robust_parsing = True
        self._parser = FrameParser(self.stats)
        self._assembler = StateAssembler(state_source)
        self._tlog = TlogWriter(tlog) if isinstance(tlog, (str, bytes)) or hasattr(tlog, "__fspath__") else tlog
        self._write_lock = threading.Lock()
        self._timer_lock = threading.Lock()
        self._pending: StateEvent | None = None
        self.latest: StateEvent | None = None
        self._acks: dict[int, object] = {}
        self._monitor: dict[int, list] | None = None
        self._hold: tuple | None = None
        self._waited_state_us = -1  # vehicle time of the last state answered inside a wait (_wait_for)
        self._hold_period_s = 0.05
        self._last_actuator_s = 0.0
        self._next_heartbeat_s = 0.0  # send the first one at once: a listening peer learns our address
        self._next_flush_s = time.monotonic() + 1.0
        self._t0 = self.opened_s = time.monotonic()
        self._offboard_by_us = False
        self._closed = False
        self.close_errors: list[BaseException] = []
        self.vehicle_texts: collections.deque[VehicleText] = collections.deque(maxlen=100)
        self.on_statustext: Callable[[VehicleText], None] | None = None  # e.g. print them as they come
        self._chunks: dict[int, list[str]] = {}

    @classmethod
    def open(cls, url: str | LinkUrl, *, transport_options: dict | None = None, **kwargs) -> "Session":
        """Parse ``url``, open its transport and wrap it in a session (``kwargs`` go to ``__init__``)."""
        parsed = parse_url(url) if isinstance(url, str) else url
        transport = open_transport(parsed, **(transport_options or {}))
        try:
            return cls(transport, **kwargs)
        except BaseException:
            transport.close()  # e.g. the tlog could not be created: do not leak the socket
            raise

    @property
    def system_id(self) -> int:
        return self._mav.srcSystem

    @property
    def component_id(self) -> int:
        return self._mav.srcComponent

    @property
    def state_driver(self) -> str | None:
        """Which message completes states: ``"odometry"``, ``"attitude"`` or None (not decided yet)."""
        return self._assembler.driver

    # ------------------------------------------------------------------ receiving

    def pump(self, timeout_s: float = 0.0) -> None:
        """Read once (waiting up to ``timeout_s``, cut short by the next timer), process, run timers."""
        now = time.monotonic()
        self._timers(now)
        wait = min(timeout_s, max(0.0, self._next_timer_s() - now))
        data = self.transport.read(wait)
        if data:
            self._receive(data, time.perf_counter_ns())
        self._timers(time.monotonic())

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
        mid = msg.get_msgId()  # not msg.id: some messages (HIGHRES_IMU) have a field named "id"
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
        if mid == mavlink.MAVLINK_MSG_ID_HEARTBEAT:
            v.mav_type, v.autopilot, v.base_mode = msg.type, msg.autopilot, msg.base_mode
            v.custom_mode, v.system_status = msg.custom_mode, msg.system_status
            v.heartbeats += 1
            v.last_heartbeat_s = time.monotonic()
            self.stats.heartbeats_in += 1
            return
        if mid == mavlink.MAVLINK_MSG_ID_COMMAND_ACK:
            if msg.target_system in (0, self.system_id):
                self._acks[msg.command] = msg
            return
        if mid == mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE:
            v.landed_state = msg.landed_state
            return
        if mid == mavlink.MAVLINK_MSG_ID_STATUSTEXT:
            self._statustext(msg)
            return
        if self._monitor is not None and mid in self._monitor:
            t = getattr(msg, "time_usec", None)
            self._monitor[mid].append((t * 1e-6 if t is not None else msg.time_boot_ms * 1e-3, time.monotonic()))
        state = self._assembler.feed(msg)
        a = self._assembler
        self.stats.odometry_frame_unsupported = a.unsupported_frames
        if state is None:
            return
        self.stats.states_nonfinite = a.nonfinite
        self.stats.states += 1
        if self._pending is not None:
            self.stats.states_superseded += 1
        ev = StateEvent(state, arrival_ns, msg.get_type(), self.stats.states,
                        int(round(state.time_s * 1e6)))
        self._pending = self.latest = ev

    def _statustext(self, msg) -> None:
        """Collect the vehicle's STATUSTEXT (PX4 explains refusals and failsafes there); a long text comes in
        50-character chunks sharing a non-zero ``id``, the last one shorter (MAVLink 2 extension fields)."""
        text = msg.text if isinstance(msg.text, str) else bytes(msg.text).decode("utf-8", "replace")
        text = text.split("\0", 1)[0]
        chunk_id = getattr(msg, "id", 0) or 0
        if chunk_id:
            if chunk_id not in self._chunks and len(self._chunks) >= 8:  # a lost last chunk must not pile up
                del self._chunks[next(iter(self._chunks))]
            parts = self._chunks.setdefault(chunk_id, [])
            parts.append(text)
            if len(text) >= 50:
                return  # more to come
            text = "".join(self._chunks.pop(chunk_id))
        entry = VehicleText(time.monotonic(), int(msg.severity), text)
        self.vehicle_texts.append(entry)
        self.stats.statustexts_in += 1
        if self.on_statustext is not None:
            self.on_statustext(entry)

    def vehicle_texts_since(self, t_monotonic: float) -> tuple[str, ...]:
        return tuple(e.text for e in self.vehicle_texts if e.time_s >= t_monotonic)

    def _lock_candidate(self, msg, src_sys: int) -> bool:
        """An autopilot's HEARTBEAT: from component AUTOPILOT1 (as MAVSDK's ``is_autopilot``: a camera, gimbal or
        radio of the same system that fills in its autopilot field must not be mistaken for it), not a ground
        station's or a companion computer's, from ``target_system`` when one is given."""
        return (msg.get_msgId() == mavlink.MAVLINK_MSG_ID_HEARTBEAT
                and msg.get_srcComponent() == mavlink.MAV_COMP_ID_AUTOPILOT1
                and msg.autopilot != mavlink.MAV_AUTOPILOT_INVALID
                and msg.type not in (mavlink.MAV_TYPE_GCS, mavlink.MAV_TYPE_ONBOARD_CONTROLLER)
                and (self.target_system is None or src_sys == self.target_system))

    def wait_state(self, timeout_s: float) -> StateEvent | None:
        """Block until a new state is complete (None after ``timeout_s``). With ``latest_only`` the bytes
        already queued are read first and the newest state is returned (older ones count as superseded)."""
        if self._pending is None:
            deadline = time.monotonic() + timeout_s
            while self._pending is None:
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    self._drain(stop_at_state=True)  # a last look at what is already queued
                    if self._pending is None:
                        return None
                    break
                self.pump(remaining)
        if self.latest_only:
            self._drain(stop_at_state=False)
        ev, self._pending = self._pending, None
        self._answer_due = True
        return ev

    def _drain(self, stop_at_state: bool) -> None:
        """Process what is queued without waiting (bounded: a flood must not starve the caller)."""
        read = self.transport.read
        for _ in range(_MAX_DRAIN_READS):
            data = read(0.0)
            if not data:
                return
            self._receive(data, time.perf_counter_ns())
            if stop_at_state and self._pending is not None:
                return

    def poll_state(self) -> StateEvent | None:
        """Non-blocking :meth:`wait_state`."""
        return self.wait_state(0.0)

    def _wait_for(self, predicate: Callable[[], bool], timeout_s: float) -> bool:
        """Pump until ``predicate()`` or timeout. While a setpoint is held it answers every new state (so a
        lockstep simulation keeps stepping during commands and confirmations)."""
        deadline = time.monotonic() + timeout_s
        while True:
            if predicate():
                return True
            if self._pending is not None:
                ev, self._pending = self._pending, None
                # a state repeated at the same vehicle time (a lockstep simulator streaming its frozen first
                # step, say) is not a new step: answering it would step the simulation twice for one state
                last = self._waited_state_us
                if ev.time_us > last or ev.time_us < last - 1_000_000:  # (a clock that jumps back: a reboot)
                    self._waited_state_us = ev.time_us
                    self._answer_due = True
                    if self._hold is not None:
                        self._send_controls(self._hold, None)
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return predicate()
            self.pump(min(remaining, 0.05))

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
        if self._hold is not None and self.vehicle.system_id is not None:
            t = min(t, self._last_actuator_s + self._hold_period_s)
        return t

    def _timers(self, now: float) -> None:
        if not self._timer_lock.acquire(blocking=False):
            return
        try:
            if now >= self._next_heartbeat_s:
                self.send_heartbeat()
                self._next_heartbeat_s = max(self._next_heartbeat_s + self.heartbeat_period_s, now)
            hold = self._hold
            if hold is not None and self.vehicle.system_id is not None and \
                    now - self._last_actuator_s >= self._hold_period_s:
                self._send_controls(hold, None)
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
                    self._timers(time.monotonic())

        thread = threading.Thread(target=run, name="mavlink-keepalive", daemon=True)
        thread.start()
        try:
            yield self
        finally:
            stop.set()
            thread.join()

    @property
    def closed(self) -> bool:
        return self._closed

    def __enter__(self) -> "Session":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
