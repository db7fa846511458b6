"""The software Pixhawk's MAVLink face towards an offboard computer and a ground station, as PX4 v1.13's mavlink
module: it translates MAVLink to calls on the vehicle's parts and their state and events back to MAVLink.

In: commands (:mod:`plant.pixhawk.commands`), the parameter protocol (:mod:`plant.pixhawk.param_protocol`),
SET_ACTUATOR_CONTROL_TARGET (:mod:`plant.pixhawk.setpoints`), SET_MODE and TIMESYNC. Messages whose
target_system is neither ours nor 0 (or target_component neither 1 nor 0) are dropped and counted; a command
that does not name our system and component (or all components; broadcast only for REQUEST_AUTOPILOT_CAPABILITIES
/ REQUEST_PROTOCOL_VERSION) is acked FAILED and counted (``wrong_target``). Position and attitude setpoints are
counted and announced (only actuator setpoints here); anything else unknown is counted.

Out: the telemetry streams (:class:`plant.pixhawk.telemetry.Telemetry`), an immediate HEARTBEAT whenever the
commander's status changes, and a STATUSTEXT for each thing the commander or the face announces (also written to
the log). The offboard-loss failsafes are counted from the commander's events.
"""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from plant.pixhawk.commander import OffboardLost, Result, StatusChanged, Text
from plant.pixhawk.commands import CommandHandler, ack
from plant.pixhawk.param_protocol import ParamProtocol
from plant.pixhawk.setpoints import ActuatorIntake
from plant.pixhawk.telemetry import StreamSource, Telemetry

M = mavlink
SEVERITY = {"info": M.MAV_SEVERITY_INFO, "warning": M.MAV_SEVERITY_WARNING, "critical": M.MAV_SEVERITY_CRITICAL}
SETPOINT_MSGS = {M.MAVLINK_MSG_ID_SET_POSITION_TARGET_LOCAL_NED, M.MAVLINK_MSG_ID_SET_POSITION_TARGET_GLOBAL_INT,
                 M.MAVLINK_MSG_ID_SET_ATTITUDE_TARGET}
IGNORED = {M.MAVLINK_MSG_ID_HEARTBEAT, M.MAVLINK_MSG_ID_COMMAND_ACK, M.MAVLINK_MSG_ID_SYSTEM_TIME,
           M.MAVLINK_MSG_ID_STATUSTEXT, M.MAVLINK_MSG_ID_PING}
_ACTUATORS, _COMMAND_LONG, _COMMAND_INT = (M.MAVLINK_MSG_ID_SET_ACTUATOR_CONTROL_TARGET,
                                           M.MAVLINK_MSG_ID_COMMAND_LONG, M.MAVLINK_MSG_ID_COMMAND_INT)


class MavlinkFace:
    """``stats``: the counters it keeps (:class:`plant.pixhawk.vehicle.PixhawkStats`); the parts it speaks for:
    ``commander``, ``flight`` (also the clock), ``sensors`` (the HIL peer), ``estimator``, ``params``, ``home``."""

    def __init__(self, *, stats, commander, flight, sensors, estimator, params, home, mav_type: int,
                 output_names, system_id: int, log=print):
        self.sysid, self.compid = system_id, M.MAV_COMP_ID_AUTOPILOT1
        self._stats, self._flight, self._log = stats, flight, log
        self._last_text_us: dict[str, int] = {}
        source = StreamSource(mav_type, system_id, commander, flight, sensors, estimator, params, home, stats)
        self.telemetry = Telemetry(source, flight)
        self._commands = CommandHandler(commander=commander, telemetry=self.telemetry, estimator=estimator,
                                        clock=flight, announce=self.statustext, stats=stats, system_id=system_id,
                                        component_id=self.compid)
        self._param_protocol = ParamProtocol(params, announce=self.statustext, stats=stats)
        self._actuators = ActuatorIntake(commander=commander, flight=flight, params=params,
                                         output_names=output_names, announce=self.statustext, stats=stats)
        commander.subscribe(self.on_commander)

    @property
    def stats(self):
        return self._stats

    @property
    def links(self) -> dict:
        return self.telemetry.links

    def add_link(self, name: str, link, default_hz: dict) -> None:
        """A MAVLink endpoint (``offboard``, ``gcs``) with its own streams at ``default_hz`` (id -> Hz)."""
        self.telemetry.add_link(name, link, default_hz)
        self._stats.links = tuple(self.telemetry.links.values())

    # ---------------------------------------------------------------- out
    def statustext(self, text: str, severity: str = "info", key: str | None = None, every_s: float = 1.0) -> None:
        """Announce ``text`` on every link; with ``key``, at most once per ``every_s`` of simulation time."""
        now = self._flight.now_us
        if key is not None:
            last = self._last_text_us.get(key)
            if last is not None and now - last < every_s * 1e6:
                return
            self._last_text_us[key] = now
        self._log(f"[pixhawk t={now / 1e6:.3f}] {text}")
        self.telemetry.send_all(M.MAVLink_statustext_message(SEVERITY[severity], text[:50].encode(), 0, 0))

    def on_commander(self, event) -> None:
        kind = type(event)
        if kind is Text:
            self.statustext(event.text, event.severity)
        elif kind is StatusChanged:
            self.telemetry.heartbeat_now()
        elif kind is OffboardLost:
            self._stats.failsafes += 1
            self._stats.last_offboard_gap_s = event.gap_s

    # The lockstep runner's view of a face (plant.pixhawk.runner): streams on simulation time, keep-alive.
    def service_streams(self, schedule_us: int | None = None) -> None:
        self.telemetry.service(schedule_us)

    def service_streams_ahead(self, at_us: int, next_sample_us: int) -> bool:
        return self.telemetry.service_ahead(at_us, next_sample_us)

    def reset_stream_schedule(self) -> None:
        self.telemetry.reset_schedule()

    def keep_alive(self, wall_s: float) -> None:
        self.telemetry.keep_alive(wall_s)

    # ----------------------------------------------------------------- in
    def handle(self, msg, link) -> bool:
        """Handle one message from the offboard computer or GCS; True if it was an actuator message addressed to
        us that advances lockstep time (the runner then steps one control period)."""
        mid, stats = msg.get_msgId(), self._stats
        if (mid == _COMMAND_LONG or mid == _COMMAND_INT) and not self._commands.for_us(msg):
            stats.wrong_target += 1
            link.send(ack(msg.command, Result.FAILED, msg))
            return False
        ts = getattr(msg, "target_system", None)
        if ts is not None and ts not in (0, self.sysid):
            stats.wrong_target += 1
            return False
        tc = getattr(msg, "target_component", None)
        if tc is not None and tc not in (0, self.compid):
            stats.wrong_target += 1
            return False
        if mid == _ACTUATORS:
            return self._actuators.actuator_target(msg)
        self._dispatch(mid, msg, link)
        return False

    def _dispatch(self, mid: int, msg, link) -> None:
        if mid == _COMMAND_LONG:
            self._commands.command_long(msg, link)
        elif mid == _COMMAND_INT:
            self._commands.command_int(msg, link)
        elif mid == M.MAVLINK_MSG_ID_PARAM_REQUEST_LIST:
            self._param_protocol.send_list(link)
        elif mid == M.MAVLINK_MSG_ID_PARAM_REQUEST_READ:
            self._param_protocol.read(msg, link)
        elif mid == M.MAVLINK_MSG_ID_PARAM_SET:
            self._param_protocol.set(msg, link)
        elif mid == M.MAVLINK_MSG_ID_SET_MODE:
            self._commands.set_mode_message(msg)
        elif mid == M.MAVLINK_MSG_ID_TIMESYNC:
            if msg.tc1 == 0:
                link.send(M.MAVLink_timesync_message(self._flight.now_us * 1000, msg.ts1))
        elif mid in SETPOINT_MSGS:
            self._stats.unsupported_setpoint += 1
            self.statustext("Only SET_ACTUATOR_CONTROL_TARGET setpoints", "warning", key="sp_type", every_s=5.0)
        elif mid not in IGNORED:
            self._stats.unhandled += 1
