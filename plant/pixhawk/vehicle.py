"""The software Pixhawk: a MAVLink 2 vehicle that behaves like PX4 towards an offboard computer (§4).

Two faces:

- **HIL peer** of :class:`plant.hil.HilBridge` over an in-process link, exactly as PX4 SITL is on TCP:
  it asks for HIL_STATE_QUATERNION with SET_MESSAGE_INTERVAL, consumes HIL_SENSOR / HIL_GPS /
  HIL_STATE_QUATERNION, and answers every HIL_SENSOR with HIL_ACTUATOR_CONTROLS (lockstep flag set,
  ``mode`` bit 128 when armed). Each HIL_SENSOR is one tick of its "flight stack": offboard-loss
  check, the land detector, the Hold/Land controllers, the outputs.
- **Vehicle** towards the offboard computer and a ground station: HEARTBEAT (MAV_AUTOPILOT_PX4, PX4
  custom_mode ``main << 16 | sub << 24``), commands (:mod:`plant.pixhawk_commands`), parameters
  (:mod:`plant.pixhawk_params`), streams (:mod:`plant.pixhawk_streams`) and actuator input.

Actuator input: SET_ACTUATOR_CONTROL_TARGET (139), group 0, applied only when armed and in OFFBOARD
(PX4 ≤ v1.13 with a passthrough mixer, MAV_FWDEXTSP = 1): ``controls[i]`` → plant output i (PX4
output-function order), motors in [0, 1], servos in [-1, 1]. Every valid 139 addressed to us feeds
the offboard setpoint stream, whatever the mode (PX4 counts setpoints before the switch). Refused or
malformed ones are counted (:class:`PixhawkStats`) and announced by a rate-limited STATUSTEXT: NaN or
values outside [-1, 1] reject the message (the last good setpoint stays); a motor value in [-1, 0) is
clamped to 0.

Offboard rules (PX4 v1.13, commander's state machine): switching to OFFBOARD, or arming in OFFBOARD, is
refused with MAV_RESULT_TEMPORARILY_REJECTED and a STATUSTEXT unless a setpoint arrived within
COM_OF_LOSS_T. OFFBOARD is then the *selected* mode; in it and armed, a gap longer than COM_OF_LOSS_T
(simulation time, checked every tick) is an offboard loss: the failsafe takes over the *flown* mode,
announced by a STATUSTEXT (with the measured gap) and an immediate HEARTBEAT in that mode, by COM_OBL_ACT
(there is no RC): 0 Land (default: descend at MPC_LAND_SPEED where the loss happened), 1 Hold, 2 Return
(Hold here), 3 Terminate (outputs off, disarmed, cannot re-arm), 4 Lockdown (outputs off, still armed),
-1 Disabled (the last setpoint stays). As in PX4 the selected mode stays OFFBOARD: when setpoints come
back, the vehicle flies OFFBOARD again (except after Terminate). Selecting any other mode ends it.
Auto-disarm (PX4 COM_DISARM_LAND, COM_DISARM_PRFLT), in every mode: landed for COM_DISARM_LAND s after
having taken off, or not taken off COM_DISARM_PRFLT s after arming.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields

from pymavlink.dialects.v20 import common as mavlink

from plant.pixhawk import streams as streams
from plant.pixhawk.estimator import Estimator, EstimatorConfig, LocalTangent, TruthSample
from mavio.codec import constructor
from plant.pixhawk.commands import CommandHandler
from plant.pixhawk.airframe import PixhawkAirframe
from plant.pixhawk.nav import LandDetector, make_nav
from plant.pixhawk.params import (OBL_DISABLED, OBL_HOLD, OBL_LOCKDOWN, OBL_RETURN, OBL_TERMINATE, ParamStore,
                             estimator_config)

M = mavlink
MODES = {"MANUAL": (1, 0), "ALTCTL": (2, 0), "POSCTL": (3, 0), "OFFBOARD": (6, 0), "STABILIZED": (7, 0),
         "HOLD": (4, 3), "LAND": (4, 6)}
MODE_NAMES = {v: k for k, v in MODES.items()}
_hil_actuators = constructor(M.MAVLink_hil_actuator_controls_message)
SEVERITY = {"info": M.MAV_SEVERITY_INFO, "warning": M.MAV_SEVERITY_WARNING, "critical": M.MAV_SEVERITY_CRITICAL}


@dataclass
class PixhawkStats:
    """Counters of what came in and what was done with it (bad input is counted, never fatal)."""

    setpoints: int = 0
    setpoints_applied: int = 0
    refused_disarmed: int = 0
    refused_not_offboard: int = 0
    refused_not_forwarded: int = 0  # MAV_FWDEXTSP = 0: dropped, no offboard signal
    rejected_nan: int = 0
    rejected_range: int = 0
    clamped: int = 0
    bad_group: int = 0
    wrong_target: int = 0
    unsupported_setpoint: int = 0
    unsupported_commands: int = 0
    commands: int = 0
    params_unknown: int = 0
    params_rejected: int = 0
    unhandled: int = 0
    failsafes: int = 0
    last_offboard_gap_s: float = 0.0
    links: tuple = ()

    def bad_frames_total(self) -> int:
        return sum(l.stats.bad_frames + l.stats.unknown_ids for l in self.links) & 0xFFFF

    def as_dict(self) -> dict:
        d = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "links"}
        for i, l in enumerate(self.links):
            d[f"link{i}"] = {**l.stats.as_dict(), **l.transport.stats.as_dict()}
        return d


class SoftwarePixhawk:
    def __init__(self, *, airframe: PixhawkAirframe, output_names, hil_link, home,
                 in_air: bool = False, seed: int = 0, params: dict | None = None, sensor_noise: bool = True,
                 system_id: int = 1, log=print):
        """``airframe``: the autopilot's own figures (MAV_TYPE, Hold/Land geometry), from the plant's JSBSim
        model (:func:`plant.pixhawk_airframe.from_model`)."""
        self.airframe, self.kind, self.mav_type = airframe.name, airframe.kind, airframe.mav_type
        self.output_names = tuple(output_names)
        self.sysid, self.compid, self.log = system_id, M.MAV_COMP_ID_AUTOPILOT1, log
        self.hil = hil_link
        self.hil.handler = self.on_hil
        self.links: dict[str, object] = {}
        self.stream_sets: dict[str, streams.StreamSet] = {}
        self.stats = PixhawkStats()
        self.origin = LocalTangent(*home)
        self.estimator = Estimator(self.origin, EstimatorConfig(), seed)
        overrides = {"MAV_TYPE": airframe.mav_type, "SIM_SENS_NOISE": int(sensor_noise), "MAV_SYS_ID": system_id}
        overrides.update(params or {})
        self.params = ParamStore(overrides, on_change=self._param_changed)
        self.estimator.configure(estimator_config(self.params))
        self.nav = make_nav(airframe, self.output_names)
        self.multicopter = airframe.kind == "multicopter"
        self.landing = LandDetector(self.multicopter, landed=not in_air)
        self.now_us = 0
        self.armed = in_air
        self.mode = MODES["HOLD"] if in_air else MODES["MANUAL"]
        self.terminated = False
        self.failsafe = False  # an offboard loss flies the mode (COM_OBL_ACT) while OFFBOARD stays selected
        self.lockdown = False  # COM_OBL_ACT 4: outputs off, still armed
        self.offboard_selected = False  # PX4's main state OFFBOARD (the flown mode can be a failsafe's)
        self._taken_off = in_air  # since arming (PX4 _have_taken_off_since_arming)
        self._armed_at_us = 0
        self.outputs = [0.0] * len(self.output_names)
        self._pad16 = [0.0] * (16 - len(self.output_names))
        self.setpoint: list[float] | None = None
        self.last_setpoint_us: int | None = None
        self.last_imu = self.last_gps = None
        self._nav_reset_pending = in_air
        self._landed_since_us = None
        self._last_text_us: dict[str, int] = {}
        self._last_tick_us = 0
        self.last_heartbeat_wall = time.monotonic()
        self._next_land_check_us = 0
        self.hil.send(M.MAVLink_heartbeat_message(M.MAV_TYPE_GENERIC, M.MAV_AUTOPILOT_PX4, 0, 0, 0, 3))
        self.hil.send(M.MAVLink_command_long_message(1, 0, M.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                     M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, 1000, 0, 0, 0, 0, 0))
        self.commands = CommandHandler(self)

    # ----------------------------------------------------------------- links
    def add_link(self, name: str, link, default_hz: dict) -> None:
        self.links[name] = link
        self.stream_sets[name] = streams.StreamSet(default_hz)
        self.stats.links = tuple(self.links.values())

    def send_all(self, msg) -> None:
        for link in self.links.values():
            link.send(msg)

    def heartbeat_now(self) -> None:
        """An extra HEARTBEAT on every link (mode/arming changes; wall-clock keep-alive in lockstep)."""
        self.send_all(streams.b_heartbeat(self, self.now_us, None))
        self.last_heartbeat_wall = time.monotonic()

    def statustext(self, text: str, severity: str = "info", key: str | None = None, every_s: float = 1.0) -> None:
        """Announce ``text`` on every link; with ``key``, at most once per ``every_s`` of simulation time."""
        if key is not None:
            last = self._last_text_us.get(key)
            if last is not None and self.now_us - last < every_s * 1e6:
                return
            self._last_text_us[key] = self.now_us
        self.log(f"[pixhawk t={self.now_us / 1e6:.3f}] {text}")
        self.send_all(M.MAVLink_statustext_message(SEVERITY[severity], text[:50].encode(), 0, 0))

    def service_streams(self, schedule_us: int | None = None) -> None:
        """Send every stream message that is due on each link. Due times are simulation time, unless
        ``schedule_us`` gives another clock (the frozen start streams the frozen state on wall time)."""
        est = None
        clock = self.now_us if schedule_us is None else schedule_us
        for name, link in self.links.items():
            for msg_id in self.stream_sets[name].due(clock):
                if est is None and msg_id in streams.NEEDS_ESTIMATE:
                    est = self.estimator.estimate(self.now_us)
                    if est is None:
                        continue
                msg = streams._BUILDERS[msg_id](self, self.now_us, est)
                if msg is not None:
                    link.send(msg)
                    if msg_id == streams.HEARTBEAT:
                        self.last_heartbeat_wall = time.monotonic()

    def service_streams_ahead(self, at_us: int, next_sample_us: int) -> bool:
        """Send now the streams due at ``at_us`` (a later simulation time) that are built from the estimate alone
        (``pixhawk_streams.FROM_ESTIMATE``: ODOMETRY, ATTITUDE*, LOCAL/GLOBAL_POSITION), if the estimate at
        ``at_us`` is already known (:meth:`Estimator.predictable`, no truth sample before ``next_sample_us`` is
        still to come). They carry exactly what :meth:`service_streams` at ``at_us`` would send; that call then
        sends the rest. The lockstep loop uses it at the start of a period, so that the offboard computer
        works on the next state while the physics steps to it. Returns whether it could."""
        if not self.estimator.predictable(at_us, next_sample_us):
            return False
        est = None
        for name, link in self.links.items():
            for msg_id in self.stream_sets[name].due(at_us, streams.FROM_ESTIMATE):
                if est is None:
                    est = self.estimator.estimate(at_us)
                link.send(streams._BUILDERS[msg_id](self, at_us, est))
        return True

    def reset_stream_schedule(self) -> None:
        for ss in self.stream_sets.values():
            ss.reset(self.now_us)

    def send_now(self, msg_id: int, link) -> bool:
        est = self.estimator.estimate(self.now_us)
        if msg_id in streams.NEEDS_ESTIMATE and est is None:
            return False
        msg = streams._BUILDERS[msg_id](self, self.now_us, est)
        if msg is not None:
            link.send(msg)
        return msg is not None

    # ------------------------------------------------------------ mode state
    def mode_name(self) -> str:
        return MODE_NAMES.get(self.mode, "UNKNOWN")

    def base_mode(self) -> int:
        b = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        if self.mode in (MODES["OFFBOARD"], MODES["HOLD"], MODES["LAND"]):
            b |= M.MAV_MODE_FLAG_AUTO_ENABLED | M.MAV_MODE_FLAG_GUIDED_ENABLED | M.MAV_MODE_FLAG_STABILIZE_ENABLED
        else:
            b |= M.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
        return b | (M.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)

    def custom_mode(self) -> int:
        return (self.mode[0] << 16) | (self.mode[1] << 24)

    def system_status(self) -> int:
        if self.terminated:
            return M.MAV_STATE_FLIGHT_TERMINATION
        if self.failsafe:
            return M.MAV_STATE_CRITICAL
        return M.MAV_STATE_ACTIVE if self.armed else M.MAV_STATE_STANDBY

    @property
    def landed(self) -> bool:
        return self.landing.landed

    def throttle(self) -> float:
        motors = [v for n, v in zip(self.output_names, self.outputs) if n.startswith("Motor")]
        return sum(motors) / len(motors) if motors else 0.0

    def setpoint_stream_ok(self) -> bool:
        return (self.last_setpoint_us is not None
                and self.now_us - self.last_setpoint_us <= self.params["COM_OF_LOSS_T"] * 1e6)

    def select_mode(self, name: str) -> None:
        """A mode the user selects (DO_SET_MODE, NAV_LAND): it replaces OFFBOARD and any failsafe over it."""
        self.offboard_selected = name == "OFFBOARD"
        self.failsafe = self.lockdown = False
        self.set_mode(name)

    def set_mode(self, name: str) -> None:
        """The flown mode (PX4's nav state)."""
        new = MODES[name]
        if new != self.mode:
            self.mode = new
            if name in ("HOLD", "LAND"):
                self._nav_reset_pending = True
            self.heartbeat_now()

    def set_armed(self, armed: bool, reason: str = "") -> None:
        if armed == self.armed:
            return
        self.armed = armed
        if armed:
            self._taken_off, self._armed_at_us, self._landed_since_us = False, self.now_us, None
        else:
            self.failsafe = self.lockdown = False
        self.statustext(("Armed" if armed else "Disarmed") + (f" by {reason}" if reason else ""))
        self.heartbeat_now()

    # ------------------------------------------------------- HIL peer side
    def on_hil(self, msg) -> None:
        mid = msg.get_msgId()
        if mid == M.MAVLINK_MSG_ID_HIL_SENSOR:
            self.last_imu = msg
            self.now_us = msg.time_usec
            self._tick()
        elif mid == M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION:
            self.estimator.push(TruthSample(
                msg.time_usec, msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3,
                (msg.vx * 0.01, msg.vy * 0.01, msg.vz * 0.01), tuple(msg.attitude_quaternion),
                (msg.rollspeed, msg.pitchspeed, msg.yawspeed), msg.true_airspeed * 0.01))
        elif mid == M.MAVLINK_MSG_ID_HIL_GPS:
            self.last_gps = msg

    def _tick(self) -> None:
        now = self.now_us
        dt = max(1e-6, (now - self._last_tick_us) * 1e-6) if self._last_tick_us else 1e-3
        self._last_tick_us = now
        if self.armed and self.offboard_selected and not self.terminated:
            if not self.failsafe:
                gap = (now - self.last_setpoint_us) * 1e-6 if self.last_setpoint_us is not None else math.inf
                if gap > self.params["COM_OF_LOSS_T"] and self.params.get_int("COM_OBL_ACT") != OBL_DISABLED:
                    self._offboard_lost(gap)
            elif self.setpoint_stream_ok():  # setpoints again: OFFBOARD is still the selected mode (PX4)
                self.failsafe = self.lockdown = False
                self.statustext("Failsafe mode deactivated")
                self.set_mode("OFFBOARD")
        est = None
        if now >= self._next_land_check_us:  # land detector at 50 Hz
            self._next_land_check_us = now + 20_000
            est = self.estimator.estimate(now)
            if est is not None:
                ratio = self.nav.thrust_ratio(self.outputs) if self.multicopter else self.throttle()
                self.landing.update(now, est, self.armed, ratio)
                self._auto_disarm(now)
        self.outputs = self._compute_outputs(est, dt)
        self.hil.send(_hil_actuators(now, self.outputs + self._pad16, self.base_mode(),
                                     M.HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP))

    def _compute_outputs(self, est, dt: float) -> list[float]:
        zero = [0.0] * len(self.output_names)
        if not self.armed or self.terminated or self.lockdown:
            return zero
        if self.mode == MODES["OFFBOARD"]:
            return list(self.setpoint) if self.setpoint is not None else zero
        if self.mode in (MODES["HOLD"], MODES["LAND"]):
            est = est or self.estimator.estimate(self.now_us)
            if est is None:
                return zero
            if self._nav_reset_pending:
                self.nav.reset(est)
                self._nav_reset_pending = False
            land = self.mode == MODES["LAND"]
            if land and self.landed:
                return zero  # touched down: spool down while waiting for the auto-disarm
            return self.nav.update(est, dt, land, self.params["MPC_LAND_SPEED"])
        return zero  # MANUAL & co. without RC: motors idle

    def _auto_disarm(self, now: int) -> None:
        """PX4's auto-disarm, in every mode: landed COM_DISARM_LAND s after having taken off, or still not
        taken off COM_DISARM_PRFLT s after arming (a value <= 0 disables either)."""
        if not self.armed:
            self._landed_since_us = None
            return
        if not self.landed:
            self._taken_off, self._landed_since_us = True, None
            return
        if self._taken_off:
            delay = self.params["COM_DISARM_LAND"]
            if delay <= 0:
                return
            if self._landed_since_us is None:
                self._landed_since_us = now
            if now - self._landed_since_us >= delay * 1e6:
                self.statustext("Landing detected")
                self.set_armed(False, "auto disarm on land")
            return
        delay = self.params["COM_DISARM_PRFLT"]
        if delay > 0 and now - self._armed_at_us >= delay * 1e6:
            self.statustext(f"No takeoff within {delay:g} s of arming")
            self.set_armed(False, "auto preflight disarming")

    def _offboard_lost(self, gap_s: float) -> None:
        """The offboard-loss failsafe (COM_OBL_ACT, PX4 without RC): it takes over the flown mode while OFFBOARD
        stays selected; the tick hands back to OFFBOARD when setpoints return."""
        self.stats.failsafes += 1
        self.stats.last_offboard_gap_s = gap_s
        self.failsafe = True
        act = self.params.get_int("COM_OBL_ACT")
        what = {OBL_HOLD: "Hold", OBL_RETURN: "Hold", OBL_TERMINATE: "Terminate", OBL_LOCKDOWN: "Lockdown"}.get(act, "Land")
        self.statustext(f"Failsafe: no offboard (gap {gap_s:.3f}s), {what}", "critical")
        if act == OBL_TERMINATE:
            self.terminated = True
            self.set_mode("HOLD")
            self.set_armed(False, "flight termination")
        elif act == OBL_LOCKDOWN:
            self.lockdown = True
            self.heartbeat_now()
        elif what == "Hold":
            self.set_mode("HOLD")
        else:
            self.set_mode("LAND")

    # --------------------------------------------------------- vehicle side
    def handle(self, msg, link) -> bool:
        """Handle one message from the offboard computer or GCS; True if it was an actuator message
        addressed to us (the lockstep runner advances one control period per such message)."""
        return self.commands.handle(msg, link)

    def _param_changed(self, name: str, value: float) -> None:
        if name.startswith("EST_") and hasattr(self, "params"):
            self.estimator.configure(estimator_config(self.params))
