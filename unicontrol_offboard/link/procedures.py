"""The protocol procedures of :class:`~.session.Session`: connect, commands, streams, arming, offboard.

Commands follow the MAVLink command protocol as MAVSDK's ``MavlinkCommandSender`` does: send COMMAND_LONG,
wait ``timeout_s`` (MAVSDK: ``DEFAULT_TIMEOUT_S = 0.5``) for the COMMAND_ACK of that command, on silence
resend with ``confirmation`` incremented (MAVSDK: ``DEFAULT_RETRIES = 3``); ``MAV_RESULT_IN_PROGRESS``
extends the wait without resending; any result other than ACCEPTED raises :class:`CommandDenied`.

Mode and arming changes are confirmed from the vehicle's HEARTBEAT, not from the ACK alone.

Leaving offboard goes to PX4 **AUTO.LOITER** ("Hold": main mode 4, sub mode 3). POSCTL would be the other
choice, but PX4 refuses or fails-safe out of POSCTL without RC sticks, which an offboard-only setup does not
have; Hold needs no pilot, holds position on a multicopter and loiters on a fixed-wing.
"""

from __future__ import annotations

import contextlib
import time
from typing import Iterable, Sequence

from pymavlink.dialects.v20 import common as mavlink

from . import px4
from .errors import CommandDenied, CommandTimeout, ConfirmationTimeout, LinkError, StreamError, VehicleTimeout
from .state import MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED, MSG_ODOMETRY

FORCE_MAGIC = 21196  # MAV_CMD_COMPONENT_ARM_DISARM param2: force arming/disarming
STATE_STREAMS = (MSG_ODOMETRY, MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED)
MSG_HIGHRES_IMU = mavlink.MAVLINK_MSG_ID_HIGHRES_IMU
MSG_EXTENDED_SYS_STATE = mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE
# Streams PX4 sends an onboard link by default at 10-100 Hz that the controller never reads (it takes its
# state from ODOMETRY, or ATTITUDE_QUATERNION + LOCAL_POSITION_NED). ``request_streams(trim=True)`` stops them
# on this link only (PX4 keeps one set of intervals per MAVLink instance: a ground station on another instance
# is not affected).
UNUSED_STREAMS = (mavlink.MAVLINK_MSG_ID_ATTITUDE, MSG_HIGHRES_IMU, mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
                  mavlink.MAVLINK_MSG_ID_VFR_HUD)


def msg_name(msg_id: int) -> str:
    cls = mavlink.mavlink_map.get(msg_id)
    return cls.msgname if cls is not None else str(msg_id)


class Procedures:
    """Mixin of :class:`Session`; relies on its ``pump``, ``_wait_for``, ``send_message``, ``vehicle``."""

    # After a refusal, how long to keep listening for the STATUSTEXT that says why (PX4 sends it on its own
    # stream, so it can trail the COMMAND_ACK); it goes into the CommandDenied.
    STATUSTEXT_GRACE_S = 0.05
    # What to check when a command is refused, by (command, param2): for DO_SET_MODE param2 is PX4's main mode
    refusal_hints = {
        (mavlink.MAV_CMD_DO_SET_MODE, px4.MAIN_OFFBOARD): (
            "PX4 enters OFFBOARD only while it receives a setpoint stream it accepts: SET_ACTUATOR_CONTROL_TARGET "
            "needs PX4 <= v1.13 with MAV_FWDEXTSP=1 and a passthrough mixer; PX4 v1.14 and later do not take it "
            "over MAVLink (README, 'Flying real hardware and PX4 SITL')"),
    }

    # ------------------------------------------------------------------ connect

    def connect(self, timeout_s: float = 10.0):
        """Wait for an autopilot's HEARTBEAT and lock onto its system/component (others are ignored from then
        on). Raises :class:`VehicleTimeout` naming the URL."""
        if not self._wait_for(lambda: self.vehicle.heartbeats > 0, timeout_s):
            n = self.stats.foreign_frames
            heard = f"{n} frames from non-autopilot systems" if n else "no MAVLink frame received"
            raise VehicleTimeout(self.url, timeout_s, f"{self.transport.describe()}; {heard}")
        return self.vehicle

    def _require_vehicle(self) -> None:
        if not self.vehicle.locked:
            raise LinkError(f"{self.url}: not connected to a vehicle yet (call connect())")

    # ------------------------------------------------------------------ commands

    def command(self, command: int, *params: float, timeout_s: float = 0.5, retries: int = 3,
                in_progress_timeout_s: float = 3.0):
        """COMMAND_LONG with up to 7 params; returns the ACCEPTED COMMAND_ACK (see module docstring)."""
        self._require_vehicle()
        if len(params) > 7:
            raise ValueError("COMMAND_LONG has 7 parameters")
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        v = self.vehicle
        self._acks.pop(command, None)
        self.stats.commands += 1
        t_sent = time.monotonic()
        for attempt in range(retries + 1):
            if attempt:
                self.stats.command_retries += 1
            self.send_message(mavlink.MAVLink_command_long_message(
                v.system_id, v.component_id, command, min(attempt, 255), *p))
            wait, in_progress = timeout_s, False
            while self._wait_for(lambda: command in self._acks, wait):
                ack = self._acks.pop(command)
                if ack.result == mavlink.MAV_RESULT_ACCEPTED:
                    return ack
                if ack.result != mavlink.MAV_RESULT_IN_PROGRESS:
                    self._wait_for(lambda: False, self.STATUSTEXT_GRACE_S)  # PX4's reason may follow the ack
                    raise CommandDenied(command, ack.result, ack.progress, ack.result_param2,
                                        vehicle_says=self.vehicle_texts_since(t_sent),
                                        hint=self.refusal_hints.get((command, int(p[1]) if p else 0), ""))
                wait, in_progress = in_progress_timeout_s, True
            if in_progress:
                raise CommandTimeout(command, attempt + 1, in_progress_timeout_s)
        raise CommandTimeout(command, retries + 1, timeout_s)

    def _confirm(self, predicate, timeout_s: float, what: str) -> None:
        if not self._wait_for(predicate, timeout_s):
            raise ConfirmationTimeout(
                f"{self.url}: {what} was accepted, but after {timeout_s:g} s the HEARTBEAT still says "
                f"{self.vehicle}")

    # ------------------------------------------------------------------ streams

    def set_message_interval(self, msg_id: int, rate_hz: float, **command_options) -> None:
        """MAV_CMD_SET_MESSAGE_INTERVAL (511): param1 message id, param2 interval in µs (-1 disables)."""
        interval_us = -1.0 if rate_hz <= 0.0 else 1e6 / rate_hz
        self.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, interval_us, **command_options)

    def measure_streams(self, msg_ids: Iterable[int], window_s: float) -> dict:
        """Count the listed messages for ``window_s``; rate from the messages' own timestamps (so it is the
        vehicle-clock rate also when a lockstep simulation runs faster or slower than real time)."""
        self._monitor = {mid: [] for mid in msg_ids}
        try:
            self._wait_for(lambda: False, window_s)
        finally:
            samples, self._monitor = self._monitor, None
        report = {}
        for mid, rows in samples.items():
            n = len(rows)
            span = rows[-1][0] - rows[0][0] if n > 1 else 0.0
            hz = (n - 1) / span if span > 0.0 else (n / window_s if window_s > 0 else 0.0)
            report[msg_name(mid)] = {"count": n, "rate_hz": hz, "wall_rate_hz": n / window_s if window_s else 0.0}
        return report

    def request_streams(self, rate_hz: float = 200.0, *, imu: bool = False, check_s: float = 1.0,
                        min_fraction: float = 0.45, landed_state_hz: float = 2.0, trim: bool = True,
                        **command_options) -> dict:
        """Ask for the state streams at ``rate_hz`` (SET_MESSAGE_INTERVAL) and check for ``check_s`` that they
        arrive at ≥ ``min_fraction`` of it; EXTENDED_SYS_STATE at ``landed_state_hz`` (optional). A state
        needs ODOMETRY, or ATTITUDE_QUATERNION with LOCAL_POSITION_NED; the state driver is set from what
        arrived. Raises :class:`StreamError`.

        Bandwidth first, in this order. With ``trim``, the streams this link never reads
        (:data:`UNUSED_STREAMS`; HIGHRES_IMU only unless ``imu``) are stopped before anything is measured
        (interval -1, which PX4 honours per MAVLink instance). Then ODOMETRY alone is asked for and measured;
        only if it does not arrive are ATTITUDE_QUATERNION and LOCAL_POSITION_NED. The state streams not used
        are stopped too (PX4 sends them by default). On a serial link PX4 gives MAVLink half the baud rate
        (MAV_x_RATE 0: baud/20, 46 kB/s at 921600) and slows *every* stream when the asked-for ones do not fit
        — three state streams at 200 Hz would not. PX4's EKF2 publishes odometry at most every 10 ms, so a
        real PX4 answers a 200 Hz request with 100 Hz: the default ``min_fraction`` accepts that, and the
        loop, driven by the states, runs at the rate they arrive (the report says it). A refusal is recorded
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
        source = self._assembler.source
        candidates = [(d, ids) for d, ids in (("odometry", (MSG_ODOMETRY,)),
                                              ("attitude", (MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED)))
                      if source in ("auto", d)]
        extra = [MSG_HIGHRES_IMU] if imu else []

        def ok(mid: int) -> bool:
            m = report["streams"].get(msg_name(mid))
            return m is not None and m["count"] >= 3 and m["rate_hz"] >= min_fraction * rate_hz

        driver = None
        for name, ids in candidates:
            self._ask_streams(list(ids) + extra, rate_hz, report, command_options)
            extra = []  # (asked once)
            if check_s <= 0.0:
                continue  # no check: every candidate asked for, the first state message decides
            report["streams"].update(self.measure_streams(list(ids) + ([MSG_HIGHRES_IMU] if imu else []), check_s))
            if all(ok(mid) for mid in ids):
                driver = name
                break
        if check_s <= 0.0:
            return report
        if driver is None or (imu and not ok(MSG_HIGHRES_IMU)):
            measured = report["streams"]
            rows = ", ".join(
                f"{n} {m['count']} msgs at {m['rate_hz']:.0f} Hz" + (f" [{report['refused'][n]}]" if n in report["refused"]
                                                                     else "")
                for n, m in measured.items() if not ok(getattr(mavlink, f"MAVLINK_MSG_ID_{n}")))
            raise StreamError(
                f"{self.url}: state streams below {min_fraction:.0%} of {rate_hz:g} Hz in {check_s:g} s: {rows}; "
                "a state needs ODOMETRY, or ATTITUDE_QUATERNION and LOCAL_POSITION_NED", report)
        if source == "auto":
            self._assembler.driver = driver
        if trim:  # the state streams the driver does not need (PX4 streams them by default on an onboard link)
            idle = [MSG_ATTITUDE_QUATERNION, MSG_LOCAL_POSITION_NED] if driver == "odometry" else [MSG_ODOMETRY]
            self._stop_streams(idle, report, command_options)
        if self.control_period_s is None:
            self.control_period_s = 1.0 / rate_hz  # the control clock of actuators.py
        report["driver"] = self._assembler.driver
        return report

    def _ask_streams(self, msg_ids, rate_hz: float, report: dict, command_options: dict) -> None:
        for mid in msg_ids:
            try:
                self.set_message_interval(mid, rate_hz, **command_options)
            except (CommandDenied, CommandTimeout) as exc:
                report["refused"][msg_name(mid)] = str(exc)

    def _stop_streams(self, msg_ids, report: dict, command_options: dict) -> None:
        for mid in msg_ids:
            try:
                self.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mid, -1.0, **command_options)
                report["trimmed"].append(msg_name(mid))
            except CommandDenied:
                pass
            except CommandTimeout:
                break  # the vehicle stopped answering commands: do not wait for each of the others

    # ------------------------------------------------------------------ arming and modes

    def arm(self, *, force: bool = False, confirm_timeout_s: float = 3.0, **command_options) -> None:
        """MAV_CMD_COMPONENT_ARM_DISARM (400) param1 = 1, confirmed by the HEARTBEAT's armed flag."""
        self.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1, FORCE_MAGIC if force else 0, **command_options)
        self._confirm(lambda: self.vehicle.armed, confirm_timeout_s, "arming")

    def disarm(self, *, force: bool = False, confirm_timeout_s: float = 3.0, **command_options) -> None:
        self.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, FORCE_MAGIC if force else 0, **command_options)
        self._confirm(lambda: not self.vehicle.armed, confirm_timeout_s, "disarming")

    def set_mode(self, main: int, sub: int = 0, *, confirm_timeout_s: float = 3.0, **command_options) -> None:
        """MAV_CMD_DO_SET_MODE (176): param1 CUSTOM_MODE_ENABLED, param2 PX4 main mode, param3 sub mode;
        confirmed when the HEARTBEAT's ``custom_mode`` shows it."""
        self.command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, main, sub,
                     **command_options)
        v = self.vehicle
        self._confirm(lambda: v.main_mode == main and (sub == 0 or v.sub_mode == sub), confirm_timeout_s,
                      f"mode {px4.mode_name(main, sub)}")

    def start_offboard(self, controls: Sequence[float], *, prestream_s: float = 0.5, prestream_count: int = 10,
                       rate_hz: float = 20.0, wall_clock: bool = True, **mode_options) -> None:
        """Stream ``controls`` first — at least ``prestream_count`` setpoints over ``prestream_s`` of wall or
        vehicle time, whichever passes first (PX4 only enters OFFBOARD with a live setpoint stream; in lockstep
        simulation the vehicle clock runs ahead) — then switch to OFFBOARD (main mode 6) and confirm it from
        the HEARTBEAT. The setpoint stays held: call ``hold_setpoint(None)`` once the loop sends its own.

        ``wall_clock=False`` (a lockstep simulation): vehicle time only, so that how long the prestream lasts
        — and with it the state the flight starts from — does not depend on how busy the machine is."""
        self._require_vehicle()
        self.hold_setpoint(controls, rate_hz)
        n0, wall0 = self.stats.actuator_msgs, time.monotonic()
        veh0 = self.latest.time_us if self.latest is not None else None
        self._send_controls(self._hold, None)

        def streamed() -> bool:
            if self.stats.actuator_msgs - n0 < prestream_count:
                return False
            if wall_clock and time.monotonic() - wall0 >= prestream_s:
                return True
            return veh0 is not None and self.latest.time_us - veh0 >= prestream_s * 1e6

        self._wait_for(streamed, 2.0 * max(prestream_s, prestream_count / rate_hz) + 1.0)
        self._offboard_by_us = True
        self.set_mode(px4.MAIN_OFFBOARD, 0, **mode_options)

    def leave_offboard(self, main: int = px4.MAIN_AUTO, sub: int = px4.SUB_AUTO_LOITER, **mode_options) -> None:
        """Switch from OFFBOARD to AUTO.LOITER (Hold) unless the vehicle already left OFFBOARD. PX4 refuses Hold
        without a global position estimate (indoors, motion capture): then AUTO.LAND, which needs only a local
        one — rather than leaving the vehicle in OFFBOARD with nobody sending setpoints."""
        try:
            if self.vehicle.main_mode == px4.MAIN_OFFBOARD:
                try:
                    self.set_mode(main, sub, **mode_options)
                except (CommandDenied, ConfirmationTimeout):
                    if (main, sub) != (px4.MAIN_AUTO, px4.SUB_AUTO_LOITER):
                        raise
                    self.set_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LAND, **mode_options)
        finally:
            self._offboard_by_us = False
            self.hold_setpoint(None)

    def wait_heartbeat(self, timeout_s: float = 3.0) -> bool:
        """Pump until the next vehicle HEARTBEAT (True) or timeout (False)."""
        n = self.vehicle.heartbeats
        return self._wait_for(lambda: self.vehicle.heartbeats > n, timeout_s)

    def pump_for(self, duration_s: float) -> None:
        """Keep the link alive (timers, held setpoint) for ``duration_s``."""
        end = time.monotonic() + duration_s
        self._wait_for(lambda: time.monotonic() >= end, duration_s)

    # ------------------------------------------------------------------ closing

    def close(self, *, disarm: bool | None = None, leave_offboard: bool = True) -> None:
        """Leave offboard (if we entered it), disarm (``True``; ``None``: only if EXTENDED_SYS_STATE says the
        vehicle is on the ground), then flush and close the tlog and the transport. Errors on the way are kept
        in ``close_errors``, never raised — except a KeyboardInterrupt, re-raised after everything is closed."""
        if self._closed:
            return
        interrupt: BaseException | None = None
        try:
            for step in (lambda: self._close_mode(leave_offboard), lambda: self._close_disarm(disarm)):
                try:
                    step()
                except KeyboardInterrupt as exc:
                    interrupt = exc
                    self.close_errors.append(exc)
                except Exception as exc:  # noqa: BLE001 - close is best effort, errors are reported
                    self.close_errors.append(exc)
        finally:
            self._closed = True
            self._hold = None
            with contextlib.suppress(Exception):
                self.transport.close()
            if self._tlog is not None:
                with self._write_lock, contextlib.suppress(Exception):
                    self._tlog.close()
        if interrupt is not None:
            raise interrupt

    def _close_mode(self, leave: bool) -> None:
        if leave and self._offboard_by_us and not self.transport.closed and self.vehicle.locked:
            self.leave_offboard()

    def _close_disarm(self, disarm: bool | None) -> None:
        v = self.vehicle
        if not v.locked or self.transport.closed or not v.armed:
            return
        if disarm or (disarm is None and v.on_ground):
            self.disarm()
