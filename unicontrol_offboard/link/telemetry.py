"""Telemetry of the MAVLink session (MAVSDK's ``Telemetry``): the state stream in, and asking for it.

States: ODOMETRY, or ATTITUDE_QUATERNION with LOCAL_POSITION_NED, assembled by :mod:`.state` into
:class:`StateEvent`; :meth:`Telemetry.wait_state` hands out the newest (with ``latest_only`` the bytes
already queued are read first; older states count as superseded).

Streams (:meth:`Telemetry.request_streams`): bandwidth first, in this order. With ``trim``, the streams this
link never reads (:data:`UNUSED_STREAMS`; HIGHRES_IMU only unless ``imu``) are stopped before anything is
measured (SET_MESSAGE_INTERVAL -1, which PX4 honours per MAVLink instance: a ground station on another
instance keeps its streams). Then ODOMETRY alone is asked for and measured; only if it does not arrive are
ATTITUDE_QUATERNION and LOCAL_POSITION_NED. The state streams not used are stopped too (PX4 sends them by
default). On a serial link PX4 gives MAVLink half the baud rate (MAV_x_RATE 0: baud/20, 46 kB/s at 921600)
and slows *every* stream when the asked-for ones do not fit — three state streams at 200 Hz would not.
PX4's EKF2 publishes odometry at most every 10 ms, so a real PX4 answers a 200 Hz request with 100 Hz: the
default ``min_fraction`` accepts that, and the loop, driven by the states, runs at the rate they arrive.
"""

from __future__ import annotations

import time
from typing import Iterable

from pymavlink.dialects.v20 import common as mavlink

from .errors import CommandDenied, CommandTimeout, StreamError
from .interface import StateEvent
from .state import MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED, MSG_ODOMETRY, StateAssembler

STATE_STREAMS = (MSG_ODOMETRY, MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED)
MSG_HIGHRES_IMU = mavlink.MAVLINK_MSG_ID_HIGHRES_IMU
MSG_EXTENDED_SYS_STATE = mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE
# Streams PX4 sends an onboard link by default at 10-100 Hz that the controller never reads
UNUSED_STREAMS = (mavlink.MAVLINK_MSG_ID_ATTITUDE, MSG_HIGHRES_IMU, mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
                  mavlink.MAVLINK_MSG_ID_VFR_HUD)
DRIVERS = (("odometry", (MSG_ODOMETRY,)), ("attitude", (MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED)))


def msg_name(msg_id: int) -> str:
    cls = mavlink.mavlink_map.get(msg_id)
    return cls.msgname if cls is not None else str(msg_id)


class Telemetry:
    """Owns the state assembler, the state waiting to be handed out (``take_pending``), the latest state and
    the stream measurements."""

    def __init__(self, core, commands, *, state_source: str = "auto", latest_only: bool = True):
        self._core = core
        self._commands = commands
        self._stats = core.stats
        self._assembler = StateAssembler(state_source)
        self.latest_only = latest_only
        self._pending: StateEvent | None = None
        self.latest: StateEvent | None = None
        self._samples: dict[int, list] = {}
        for mid in STATE_STREAMS:
            core.subscribe(mid, self._on_state_message)

    @property
    def state_driver(self) -> str | None:
        """Which message completes states: ``"odometry"``, ``"attitude"`` or None (not decided yet)."""
        return self._assembler.driver

    # ------------------------------------------------------------------ states

    def _on_state_message(self, msg, arrival_ns: int) -> None:
        a, st = self._assembler, self._stats
        state = a.feed(msg)
        st.odometry_frame_unsupported = a.unsupported_frames
        if state is None:
            return
        st.states_nonfinite = a.nonfinite
        st.states += 1
        if self._pending is not None:
            st.states_superseded += 1
        self._pending = self.latest = StateEvent(state, arrival_ns, int(round(state.time_s * 1e6)),
                                                 msg.get_type(), st.states)

    def take_pending(self) -> StateEvent | None:
        """The state received and not handed out yet (None if there is none); it is handed out now."""
        ev, self._pending = self._pending, None
        return ev

    def wait_state(self, timeout_s: float) -> StateEvent | None:
        """Block until a new state is complete (None after ``timeout_s``; see the module docstring)."""
        core = self._core
        if self._pending is None:
            deadline = time.monotonic() + timeout_s
            while self._pending is None:
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    core.receive_queued(self._has_pending)  # a last look at what is already queued
                    if self._pending is None:
                        return None
                    break
                core.pump(remaining)
        if self.latest_only:
            core.receive_queued()
        ev, self._pending = self._pending, None
        return ev

    def _has_pending(self) -> bool:
        return self._pending is not None

    # ------------------------------------------------------------------ streams

    def set_message_interval(self, msg_id: int, rate_hz: float, **command_options) -> None:
        """MAV_CMD_SET_MESSAGE_INTERVAL (511): param1 message id, param2 interval in µs (-1 disables)."""
        interval_us = -1.0 if rate_hz <= 0.0 else 1e6 / rate_hz
        self._commands.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, interval_us, **command_options)

    def measure_streams(self, msg_ids: Iterable[int], window_s: float) -> dict:
        """Count the listed messages for ``window_s``; rate from the messages' own timestamps (so it is the
        vehicle-clock rate also when a lockstep simulation runs faster or slower than real time)."""
        core = self._core
        self._samples = {mid: [] for mid in msg_ids}
        for mid in self._samples:
            core.subscribe(mid, self._on_measured)
        try:
            core.wait_for(lambda: False, window_s)
        finally:
            for mid in self._samples:
                core.unsubscribe(mid, self._on_measured)
            samples, self._samples = self._samples, {}
        report = {}
        for mid, rows in samples.items():
            n = len(rows)
            span = rows[-1][0] - rows[0][0] if n > 1 else 0.0
            hz = (n - 1) / span if span > 0.0 else (n / window_s if window_s > 0 else 0.0)
            report[msg_name(mid)] = {"count": n, "rate_hz": hz, "wall_rate_hz": n / window_s if window_s else 0.0}
        return report

    def _on_measured(self, msg, arrival_ns: int) -> None:
        rows = self._samples.get(msg.get_msgId())
        if rows is not None:
            t = getattr(msg, "time_usec", None)
            rows.append((t * 1e-6 if t is not None else msg.time_boot_ms * 1e-3, time.monotonic()))

    def request_streams(self, rate_hz: float = 200.0, *, imu: bool = False, check_s: float = 1.0,
                        min_fraction: float = 0.45, landed_state_hz: float = 2.0, trim: bool = True,
                        **command_options) -> dict:
        """Ask for the state streams at ``rate_hz`` and check for ``check_s`` that they arrive at ≥
        ``min_fraction`` of it (module docstring); EXTENDED_SYS_STATE at ``landed_state_hz`` (optional). The
        state driver is set from what arrived. Raises :class:`StreamError`. A refusal is recorded
        (``report["refused"]``); ``report["trimmed"]`` lists the streams stopped."""
        report: dict = {"requested_hz": rate_hz, "refused": {}, "trimmed": [], "streams": {}}
        if trim:
            self._stop_streams([mid for mid in UNUSED_STREAMS if not (imu and mid == MSG_HIGHRES_IMU)], report,
                               command_options)
        if landed_state_hz > 0.0:
            try:
                self.set_message_interval(MSG_EXTENDED_SYS_STATE, landed_state_hz, **command_options)
            except (CommandDenied, CommandTimeout):
                pass

        def ok(mid: int) -> bool:
            m = report["streams"].get(msg_name(mid))
            return m is not None and m["count"] >= 3 and m["rate_hz"] >= min_fraction * rate_hz

        driver = self._find_driver(rate_hz, imu, check_s, ok, report, command_options)
        if check_s <= 0.0:
            return report
        if driver is None or (imu and not ok(MSG_HIGHRES_IMU)):
            raise self._stream_error(rate_hz, check_s, min_fraction, ok, report)
        if self._assembler.source == "auto":
            self._assembler.driver = driver
        if trim:  # the state streams the driver does not need (PX4 streams them by default on an onboard link)
            idle = [MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED] if driver == "odometry" else [MSG_ODOMETRY]
            self._stop_streams(idle, report, command_options)
        report["driver"] = self._assembler.driver
        return report

    def _find_driver(self, rate_hz, imu, check_s, ok, report, command_options) -> str | None:
        """Ask for each candidate's streams in turn (ODOMETRY first) and measure them; the first one that
        arrives drives the states. With ``check_s <= 0`` every candidate is asked for, none measured."""
        source = self._assembler.source
        extra = [MSG_HIGHRES_IMU] if imu else []
        for name, ids in DRIVERS:
            if source not in ("auto", name):
                continue
            self._ask_streams(list(ids) + extra, rate_hz, report, command_options)
            extra = []  # (asked once)
            if check_s <= 0.0:
                continue  # no check: every candidate asked for, the first state message decides
            report["streams"].update(self.measure_streams(list(ids) + ([MSG_HIGHRES_IMU] if imu else []), check_s))
            if all(ok(mid) for mid in ids):
                return name
        return None

    def _stream_error(self, rate_hz, check_s, min_fraction, ok, report) -> StreamError:
        refused = report["refused"]
        rows = ", ".join(f"{n} {m['count']} msgs at {m['rate_hz']:.0f} Hz" + (f" [{refused[n]}]" if n in refused else "")
                         for n, m in report["streams"].items() if not ok(getattr(mavlink, f"MAVLINK_MSG_ID_{n}")))
        return StreamError(
            f"{self._core.url}: state streams below {min_fraction:.0%} of {rate_hz:g} Hz in {check_s:g} s: {rows}; "
            "a state needs ODOMETRY, or ATTITUDE_QUATERNION and LOCAL_POSITION_NED", report)

    def _ask_streams(self, msg_ids, rate_hz: float, report: dict, command_options: dict) -> None:
        for mid in msg_ids:
            try:
                self.set_message_interval(mid, rate_hz, **command_options)
            except (CommandDenied, CommandTimeout) as exc:
                report["refused"][msg_name(mid)] = str(exc)

    def _stop_streams(self, msg_ids, report: dict, command_options: dict) -> None:
        for mid in msg_ids:
            try:
                self._commands.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mid, -1.0, **command_options)
                report["trimmed"].append(msg_name(mid))
            except CommandDenied:
                pass
            except CommandTimeout:
                break  # the vehicle stopped answering commands: do not wait for each of the others
