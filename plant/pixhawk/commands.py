"""Inbound MAVLink of the software Pixhawk: commands, parameters, actuator setpoints, time sync.

Every COMMAND_LONG / COMMAND_INT addressed to us gets exactly one COMMAND_ACK on the link it came
from. Supported: COMPONENT_ARM_DISARM (400; disarm in the air needs param2 = 21196, as PX4),
DO_SET_MODE (176; PX4 custom modes, OFFBOARD = main 6), SET_MESSAGE_INTERVAL (511),
GET_MESSAGE_INTERVAL (510), REQUEST_MESSAGE (512), REQUEST_AUTOPILOT_CAPABILITIES (520), NAV_LAND (21),
DO_FLIGHTTERMINATION (185). Anything else: MAV_RESULT_UNSUPPORTED, counted. As PX4 v1.13 answers: a
refused arming or disarming is TEMPORARILY_REJECTED; SET_MESSAGE_INTERVAL for HEARTBEAT or a message we do not
stream is FAILED; a command that does not name our system and component (or all components; broadcast only for
REQUEST_AUTOPILOT_CAPABILITIES / REQUEST_PROTOCOL_VERSION) is acked FAILED and counted (``wrong_target``). Other
messages whose target_system is neither ours nor 0 (or target_component neither 1 nor 0) are dropped and
counted.
"""

from __future__ import annotations

import math

from pymavlink.dialects.v20 import common as mavlink

from plant.pixhawk import streams as streams
from plant.pixhawk.params import INT32, ParamError, decode_value

M = mavlink
FORCE_MAGIC = 21196
ACCEPTED, DENIED, UNSUPPORTED = M.MAV_RESULT_ACCEPTED, M.MAV_RESULT_DENIED, M.MAV_RESULT_UNSUPPORTED
TEMP_REJECTED, FAILED = M.MAV_RESULT_TEMPORARILY_REJECTED, M.MAV_RESULT_FAILED
SETPOINT_MSGS = {M.MAVLINK_MSG_ID_SET_POSITION_TARGET_LOCAL_NED, M.MAVLINK_MSG_ID_SET_POSITION_TARGET_GLOBAL_INT,
                 M.MAVLINK_MSG_ID_SET_ATTITUDE_TARGET}
_INF = (math.inf, -math.inf)
BROADCAST_COMMANDS = {M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, M.MAV_CMD_REQUEST_PROTOCOL_VERSION}
IGNORED = {M.MAVLINK_MSG_ID_HEARTBEAT, M.MAVLINK_MSG_ID_COMMAND_ACK, M.MAVLINK_MSG_ID_SYSTEM_TIME,
           M.MAVLINK_MSG_ID_STATUSTEXT, M.MAVLINK_MSG_ID_PING}


class CommandHandler:
    def __init__(self, px):
        self.px = px
        self.motors = [i for i, name in enumerate(px.output_names) if name.startswith("Motor")]

    # ------------------------------------------------------------ dispatch
    def handle(self, msg, link) -> bool:
        px, mid = self.px, msg.get_msgId()
        if mid in (M.MAVLINK_MSG_ID_COMMAND_LONG, M.MAVLINK_MSG_ID_COMMAND_INT) and not self._command_for_us(msg):
            # PX4 (mavlink_receiver evaluate_target_ok): a command must name our system and our component (or
            # all components); broadcast only for the capability/version requests. Otherwise: ack FAILED.
            px.stats.wrong_target += 1
            link.send(M.MAVLink_command_ack_message(msg.command, FAILED, 0, 0, msg.get_srcSystem(),
                                                    msg.get_srcComponent()))
            return False
        ts = getattr(msg, "target_system", None)
        if ts is not None and ts not in (0, px.sysid):
            px.stats.wrong_target += 1
            return False
        tc = getattr(msg, "target_component", None)
        if tc is not None and tc not in (0, px.compid):
            px.stats.wrong_target += 1
            return False
        if mid == M.MAVLINK_MSG_ID_SET_ACTUATOR_CONTROL_TARGET:
            return self.actuator_target(msg)
        if mid == M.MAVLINK_MSG_ID_COMMAND_LONG:
            p = (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6, msg.param7)
            self.command(msg.command, p, msg, link)
        elif mid == M.MAVLINK_MSG_ID_COMMAND_INT:
            p = (msg.param1, msg.param2, msg.param3, msg.param4, float(msg.x), float(msg.y), msg.z)
            self.command(msg.command, p, msg, link)
        elif mid == M.MAVLINK_MSG_ID_PARAM_REQUEST_LIST:
            for name in px.params.order:
                link.send(px.params.value_message(name))
        elif mid == M.MAVLINK_MSG_ID_PARAM_REQUEST_READ:
            self.param_read(msg, link)
        elif mid == M.MAVLINK_MSG_ID_PARAM_SET:
            self.param_set(msg, link)
        elif mid == M.MAVLINK_MSG_ID_SET_MODE:
            if msg.base_mode & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
                main, sub = (msg.custom_mode >> 16) & 0xFF, (msg.custom_mode >> 24) & 0xFF
                self.do_set_mode(main, sub)
        elif mid == M.MAVLINK_MSG_ID_TIMESYNC:
            if msg.tc1 == 0:
                link.send(M.MAVLink_timesync_message(px.now_us * 1000, msg.ts1))
        elif mid in SETPOINT_MSGS:
            px.stats.unsupported_setpoint += 1
            px.statustext("Only SET_ACTUATOR_CONTROL_TARGET setpoints", "warning", key="sp_type", every_s=5.0)
        elif mid not in IGNORED:
            px.stats.unhandled += 1
        return False

    # ---------------------------------------------------------- setpoints
    def actuator_target(self, msg) -> bool:
        px = self.px
        if msg.group_mlx != 0 and px.params.get_int("MAV_FWDEXTSP") == 1:
            px.last_setpoint_us = px.now_us  # PX4 publishes the offboard signal before it looks at the group
        if msg.group_mlx != 0:
            px.stats.bad_group += 1
            px.statustext(f"Actuator group {msg.group_mlx} unsupported (0 only)", "warning", key="group")
            return False
        vals = [float(v) for v in msg.controls[:len(px.output_names)]]
        total = sum(vals)
        if (total != total or total in _INF) and any(v != v or math.isinf(v) for v in vals):
            px.stats.rejected_nan += 1
            px.statustext("Actuator setpoint with NaN rejected", "warning", key="nan")
            return True
        if vals and (min(vals) < -1.0 or max(vals) > 1.0):
            px.stats.rejected_range += 1
            px.statustext("Actuator setpoint outside [-1, 1] rejected", "warning", key="range")
            return True
        for i in self.motors:
            if vals[i] < 0.0:
                vals[i] = 0.0
                px.stats.clamped += 1
        px.stats.setpoints += 1
        if px.params.get_int("MAV_FWDEXTSP") != 1:
            # PX4 <= v1.13 drops the message before anything sees it: no setpoint and no offboard signal, so
            # OFFBOARD cannot be entered, and in OFFBOARD the stream counts as lost (COM_OF_LOSS_T). The message
            # still advances lockstep time (return True): the simulation must not stall on it.
            px.stats.refused_not_forwarded += 1
            px.statustext("Actuator setpoint ignored: MAV_FWDEXTSP=0", "warning", key="fwd", every_s=5.0)
            return True
        px.last_setpoint_us = px.now_us
        px.setpoint = vals
        if not px.armed:
            px.stats.refused_disarmed += 1
            px.statustext("Actuator setpoint ignored: disarmed", "info", key="disarmed", every_s=5.0)
        elif px.mode != (6, 0):
            px.stats.refused_not_offboard += 1
            px.statustext("Actuator setpoint ignored: not OFFBOARD", "info", key="not_offboard", every_s=5.0)
        else:
            px.stats.setpoints_applied += 1
        return True

    def _command_for_us(self, msg) -> bool:
        px = self.px
        if msg.command in BROADCAST_COMMANDS:
            return msg.target_system in (0, px.sysid)
        return msg.target_system == px.sysid and msg.target_component in (px.compid, M.MAV_COMP_ID_ALL)

    # ----------------------------------------------------------- commands
    def command(self, cmd: int, p, msg, link) -> None:
        px = self.px
        px.stats.commands += 1
        handler = {
            M.MAV_CMD_COMPONENT_ARM_DISARM: self.arm_disarm,
            M.MAV_CMD_DO_SET_MODE: lambda p, l: self.set_mode_cmd(p),
            M.MAV_CMD_SET_MESSAGE_INTERVAL: self.set_interval,
            M.MAV_CMD_GET_MESSAGE_INTERVAL: self.get_interval,
            M.MAV_CMD_REQUEST_MESSAGE: self.request_message,
            M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: lambda p, l: self.request_message((148,), l),
            M.MAV_CMD_NAV_LAND: lambda p, l: self.do_set_mode(4, 6),
            M.MAV_CMD_DO_FLIGHTTERMINATION: self.terminate,
        }.get(cmd)
        if handler is None:
            px.stats.unsupported_commands += 1
            result, after = UNSUPPORTED, None
        else:
            out = handler(p, link)
            result, after = out if isinstance(out, tuple) else (out, None)
        link.send(M.MAVLink_command_ack_message(cmd, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent()))
        if after is not None:
            after()

    def arm_disarm(self, p, link):
        px = self.px
        if round(p[0]) not in (0, 1):
            return UNSUPPORTED  # (PX4 leaves such a command unanswered; an answer is kinder and still a refusal)
        if round(p[0]) == 1:
            if px.armed:
                return ACCEPTED
            if px.terminated:
                px.statustext("Arming denied: flight terminated", "critical")
                return TEMP_REJECTED
            if px.estimator.estimate(px.now_us) is None:
                px.statustext("Arming denied: no estimate yet", "warning")
                return TEMP_REJECTED
            if px.mode == (6, 0) and not px.setpoint_stream_ok():
                px.statustext("Arming denied: no offboard setpoints", "warning")
                return TEMP_REJECTED
            if px.mode == (4, 6):
                px.statustext("Arming denied: Land mode", "warning")
                return TEMP_REJECTED
            if px.mode == (4, 3):
                px._nav_reset_pending = True
            px.failsafe = px.lockdown = False
            px.set_armed(True, "command")
            return ACCEPTED
        if not px.armed:
            return ACCEPTED
        if not px.landed and round(p[1]) != FORCE_MAGIC:
            px.statustext("Disarming denied: not landed", "warning")
            return TEMP_REJECTED
        px.set_armed(False, "command")
        return ACCEPTED

    def set_mode_cmd(self, p):
        if not int(p[0]) & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            self.px.statustext("Mode change needs a PX4 custom mode", "warning")
            return DENIED
        return self.do_set_mode(int(p[1]), int(p[2]))

    def do_set_mode(self, main: int, sub: int):
        px = self.px
        if main == 6:
            if not px.setpoint_stream_ok():
                px.statustext("Switching to Offboard is currently not available", "critical")
                return TEMP_REJECTED
            px.select_mode("OFFBOARD")
            return ACCEPTED
        if main == 4 and sub in (3, 6):
            px.select_mode("HOLD" if sub == 3 else "LAND")
            return ACCEPTED
        if main in (1, 2, 3, 7):
            if px.armed:
                px.statustext("Mode needs RC: not available in flight", "warning")
                return TEMP_REJECTED
            px.select_mode({1: "MANUAL", 2: "ALTCTL", 3: "POSCTL", 7: "STABILIZED"}[main])
            return ACCEPTED
        px.statustext(f"Mode {main}/{sub} not supported", "warning")
        return DENIED

    def set_interval(self, p, link):
        px = self.px
        name = self._link_name(link)
        if int(p[0]) == M.MAVLINK_MSG_ID_HEARTBEAT:
            return FAILED  # PX4: the heartbeat's rate is not the user's to change
        ok = name is not None and px.stream_sets[name].set_interval(int(p[0]), p[1], px.now_us)
        return ACCEPTED if ok else FAILED

    def get_interval(self, p, link):
        px, name = self.px, self._link_name(link)
        if name is None or int(p[0]) not in px.stream_sets[name].interval_us:
            return DENIED
        iv = px.stream_sets[name].interval_us[int(p[0])]
        return ACCEPTED, lambda: link.send(M.MAVLink_message_interval_message(int(p[0]), iv))

    def request_message(self, p, link):
        mid = int(p[0])
        if mid not in streams._BUILDERS:
            return DENIED
        if mid in streams.NEEDS_ESTIMATE and self.px.estimator.estimate(self.px.now_us) is None:
            return TEMP_REJECTED
        return ACCEPTED, lambda: self.px.send_now(mid, link)

    def terminate(self, p, link):
        px = self.px
        if p[0] > 0.5:
            px.terminated = True
            px.statustext("Flight termination", "critical")
            px.set_armed(False, "termination")
        return ACCEPTED

    def _link_name(self, link):
        for name, l in self.px.links.items():
            if l is link:
                return name
        return None

    # --------------------------------------------------------- parameters
    def _param_name(self, raw) -> str:
        if isinstance(raw, bytes):
            raw = raw.decode(errors="replace")
        return raw.split("\x00", 1)[0]

    def param_read(self, msg, link) -> None:
        px = self.px
        name = self._param_name(msg.param_id)
        if msg.param_index >= 0:
            if msg.param_index < len(px.params.order):
                name = px.params.order[msg.param_index]
            else:
                name = ""
        if name not in px.params:
            px.stats.params_unknown += 1
            px.statustext(f"Unknown parameter {name[:16]}", "warning", key="param_unknown", every_s=0.2)
            return
        link.send(px.params.value_message(name))

    def param_set(self, msg, link) -> None:
        px = self.px
        name = self._param_name(msg.param_id)
        if name not in px.params:
            px.stats.params_unknown += 1
            px.statustext(f"Unknown parameter {name[:16]}", "warning", key="param_unknown", every_s=0.2)
            return
        d = px.params.defs[name]
        try:
            try:
                px.params.set(name, decode_value(msg.param_value, d.ptype))
            except ParamError:
                # INT32 sent C-cast (e.g. 4.0) instead of bytewise: accept it when it is a valid value
                if d.ptype != INT32 or not math.isfinite(msg.param_value):
                    raise
                px.params.set(name, msg.param_value)
        except ParamError as e:
            px.stats.params_rejected += 1
            px.statustext(f"Param rejected: {e}"[:50], "warning")
        link.send(px.params.value_message(name))  # the value now in force, changed or not
