"""MAVLink commands to the software Pixhawk: COMMAND_LONG / COMMAND_INT (and SET_MODE) translated to the
commander's and the telemetry's calls, answered as PX4 v1.13 answers them.

Every COMMAND_LONG / COMMAND_INT addressed to us gets exactly one COMMAND_ACK on the link it came from.
Supported: COMPONENT_ARM_DISARM (400; disarm in the air needs param2 = 21196, as PX4), DO_SET_MODE (176; PX4
custom modes, OFFBOARD = main 6), SET_MESSAGE_INTERVAL (511), GET_MESSAGE_INTERVAL (510), REQUEST_MESSAGE (512),
REQUEST_AUTOPILOT_CAPABILITIES (520), NAV_LAND (21), DO_FLIGHTTERMINATION (185). Anything else:
MAV_RESULT_UNSUPPORTED, counted. As PX4 v1.13 answers: a refused arming or disarming is TEMPORARILY_REJECTED;
SET_MESSAGE_INTERVAL for HEARTBEAT or a message we do not stream is FAILED. A parameter that must be a whole
number and is NaN or infinite names no message, mode or arming action: the command is refused like one naming
an unknown one (never a crash).
"""

from __future__ import annotations

import math

from pymavlink.dialects.v20 import common as mavlink

from plant.pixhawk import streams
from plant.pixhawk.commander import Result
from plant.pixhawk.mav_modes import mode_from_custom

M = mavlink
FORCE_MAGIC = 21196
BROADCAST_COMMANDS = {M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, M.MAV_CMD_REQUEST_PROTOCOL_VERSION}


def _whole(x: float, rounded: bool = False) -> int | None:
    """``x`` as a whole number (truncated, or ``rounded``); None if it is NaN or infinite."""
    if not math.isfinite(x):
        return None
    return round(x) if rounded else int(x)


def ack(cmd: int, result: int, msg):
    return M.MAVLink_command_ack_message(cmd, int(result), 0, 0, msg.get_srcSystem(), msg.get_srcComponent())


class CommandHandler:
    """``commander``, ``telemetry`` (stream intervals, messages on request), ``estimator`` (``ready``) and
    ``clock`` (``now_us``) are what the commands act on; ``announce(text, severity)`` sends a STATUSTEXT;
    ``stats`` counts (``commands``, ``unsupported_commands``)."""

    def __init__(self, *, commander, telemetry, estimator, clock, announce, stats, system_id: int,
                 component_id: int):
        self._commander, self._telemetry, self._estimator, self._clock = commander, telemetry, estimator, clock
        self._announce, self._stats = announce, stats
        self._sysid, self._compid = system_id, component_id
        self._handlers = {
            M.MAV_CMD_COMPONENT_ARM_DISARM: lambda p, link: self._arm_disarm(p),
            M.MAV_CMD_DO_SET_MODE: lambda p, link: self._set_mode_command(p),
            M.MAV_CMD_SET_MESSAGE_INTERVAL: self._set_interval,
            M.MAV_CMD_GET_MESSAGE_INTERVAL: self._get_interval,
            M.MAV_CMD_REQUEST_MESSAGE: self._request_message,
            M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: lambda p, link: self._request_message((148,), link),
            M.MAV_CMD_NAV_LAND: lambda p, link: self.set_mode(4, 6),
            M.MAV_CMD_DO_FLIGHTTERMINATION: lambda p, link: self._terminate(p),
        }

    def for_us(self, msg) -> bool:
        """PX4 (mavlink_receiver evaluate_target_ok): a command must name our system and our component (or all
        components); broadcast only for the capability/version requests."""
        if msg.command in BROADCAST_COMMANDS:
            return msg.target_system in (0, self._sysid)
        return msg.target_system == self._sysid and msg.target_component in (self._compid, M.MAV_COMP_ID_ALL)

    def command_long(self, msg, link) -> None:
        self.command(msg.command, (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6,
                                   msg.param7), msg, link)

    def command_int(self, msg, link) -> None:
        self.command(msg.command, (msg.param1, msg.param2, msg.param3, msg.param4, float(msg.x), float(msg.y),
                                   msg.z), msg, link)

    def command(self, cmd: int, p, msg, link) -> None:
        """Run one command and acknowledge it; a reply that follows the ACK (MESSAGE_INTERVAL, a requested
        message) goes after it."""
        self._stats.commands += 1
        handler = self._handlers.get(cmd)
        if handler is None:
            self._stats.unsupported_commands += 1
            result, after = Result.UNSUPPORTED, None
        else:
            out = handler(p, link)
            result, after = out if isinstance(out, tuple) else (out, None)
        link.send(ack(cmd, result, msg))
        if after is not None:
            after()

    def set_mode(self, main: int, sub: int) -> Result:
        """A PX4 custom mode (DO_SET_MODE, SET_MODE, NAV_LAND) selected."""
        name = mode_from_custom(main, sub)
        if name is None:
            self._announce(f"Mode {main}/{sub} not supported", "warning")
            return Result.DENIED
        return self._commander.select_mode(name, self._clock.now_us)

    def set_mode_message(self, msg) -> None:
        """SET_MODE (no ACK): only a PX4 custom mode means anything."""
        if msg.base_mode & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            self.set_mode((msg.custom_mode >> 16) & 0xFF, (msg.custom_mode >> 24) & 0xFF)

    # ------------------------------------------------------------ handlers
    def _arm_disarm(self, p) -> Result:
        action = _whole(p[0], rounded=True)
        if action not in (0, 1):
            return Result.UNSUPPORTED  # (PX4 leaves such a command unanswered; an answer is kinder and still a refusal)
        if action == 1:
            return self._commander.arm(self._clock.now_us)
        return self._commander.disarm(force=_whole(p[1], rounded=True) == FORCE_MAGIC)

    def _set_mode_command(self, p) -> Result:
        base, main, sub = _whole(p[0]), _whole(p[1]), _whole(p[2])
        if base is None or not base & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            self._announce("Mode change needs a PX4 custom mode", "warning")
            return Result.DENIED
        if main is None or sub is None:
            self._announce(f"Mode {p[1]}/{p[2]} not supported", "warning")
            return Result.DENIED
        return self.set_mode(main, sub)

    def _set_interval(self, p, link) -> Result:
        msg_id = _whole(p[0])
        if msg_id == M.MAVLINK_MSG_ID_HEARTBEAT:
            return Result.FAILED  # PX4: the heartbeat's rate is not the user's to change
        ss = self._telemetry.stream_set(link)
        ok = (ss is not None and msg_id is not None and math.isfinite(p[1])
              and ss.set_interval(msg_id, p[1], self._clock.now_us))
        return Result.ACCEPTED if ok else Result.FAILED

    def _get_interval(self, p, link):
        msg_id, ss = _whole(p[0]), self._telemetry.stream_set(link)
        if ss is None or msg_id not in ss.interval_us:
            return Result.DENIED
        iv = ss.interval_us[msg_id]
        return Result.ACCEPTED, lambda: link.send(M.MAVLink_message_interval_message(msg_id, iv))

    def _request_message(self, p, link):
        msg_id = _whole(p[0])
        if msg_id not in streams.BUILDERS:
            return Result.DENIED
        if msg_id in streams.NEEDS_ESTIMATE and not self._estimator.ready:
            return Result.TEMPORARILY_REJECTED
        return Result.ACCEPTED, lambda: self._telemetry.send_now(msg_id, link)

    def _terminate(self, p) -> Result:
        if p[0] > 0.5:
            return self._commander.terminate()
        return Result.ACCEPTED
