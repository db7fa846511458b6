"""The MAVLink command protocol: COMMAND_LONG (76) → COMMAND_ACK (77), with retries (MAVSDK's
``MavlinkCommandSender``).

Send COMMAND_LONG, wait ``timeout_s`` (MAVSDK: ``DEFAULT_TIMEOUT_S = 0.5``) for the COMMAND_ACK of that
command, on silence resend with ``confirmation`` incremented (MAVSDK: ``DEFAULT_RETRIES = 3``);
``MAV_RESULT_IN_PROGRESS`` extends the wait without resending; any result other than ACCEPTED raises
:class:`CommandDenied` carrying what the vehicle said (STATUSTEXT) and a hint of what to check; silence after
every attempt raises :class:`CommandTimeout`.
"""

from __future__ import annotations

import time

from pymavlink.dialects.v20 import common as mavlink

from . import px4
from .errors import CommandDenied, CommandTimeout

# What to check when a command is refused, by (command, param2): for DO_SET_MODE param2 is PX4's main mode
REFUSAL_HINTS = {
    (mavlink.MAV_CMD_DO_SET_MODE, px4.MAIN_OFFBOARD): (
        "PX4 enters OFFBOARD only while it receives a setpoint stream it accepts: SET_ACTUATOR_CONTROL_TARGET "
        "needs PX4 <= v1.13 with MAV_FWDEXTSP=1 and a passthrough mixer; PX4 v1.14 and later do not take it "
        "over MAVLink (README, 'Flying real hardware and PX4 SITL')"),
}


class Commands:
    """Owns the COMMAND_ACKs received and not yet claimed, by command id."""

    # After a refusal, how long to keep listening for the STATUSTEXT that says why (PX4 sends it on its own
    # stream, so it can trail the COMMAND_ACK); it goes into the CommandDenied.
    STATUSTEXT_GRACE_S = 0.05

    def __init__(self, core, texts):
        self._core = core
        self._texts = texts
        self._acks: dict[int, object] = {}
        self.refusal_hints = dict(REFUSAL_HINTS)
        core.subscribe(mavlink.MAVLINK_MSG_ID_COMMAND_ACK, self._on_ack)

    def _on_ack(self, msg, arrival_ns: int) -> None:
        if msg.target_system in (0, self._core.system_id):
            self._acks[msg.command] = msg

    def command(self, command: int, *params: float, timeout_s: float = 0.5, retries: int = 3,
                in_progress_timeout_s: float = 3.0):
        """COMMAND_LONG with up to 7 params; returns the ACCEPTED COMMAND_ACK (see module docstring)."""
        core = self._core
        core.require_vehicle()
        if len(params) > 7:
            raise ValueError("COMMAND_LONG has 7 parameters")
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        v = core.vehicle
        self._acks.pop(command, None)
        core.stats.commands += 1
        t_sent = time.monotonic()
        for attempt in range(retries + 1):
            if attempt:
                core.stats.command_retries += 1
            core.send_message(mavlink.MAVLink_command_long_message(
                v.system_id, v.component_id, command, min(attempt, 255), *p))
            wait, in_progress = timeout_s, False
            while core.wait_for(lambda: command in self._acks, wait):
                ack = self._acks.pop(command)
                if ack.result == mavlink.MAV_RESULT_ACCEPTED:
                    return ack
                if ack.result != mavlink.MAV_RESULT_IN_PROGRESS:
                    raise self._denied(command, ack, p, t_sent)
                wait, in_progress = in_progress_timeout_s, True
            if in_progress:
                raise CommandTimeout(command, attempt + 1, in_progress_timeout_s)
        raise CommandTimeout(command, retries + 1, timeout_s)

    def _denied(self, command: int, ack, params: list, t_sent: float) -> CommandDenied:
        self._core.wait_for(lambda: False, self.STATUSTEXT_GRACE_S)  # PX4's reason may follow the ack
        return CommandDenied(command, ack.result, ack.progress, ack.result_param2,
                             vehicle_says=self._texts.since(t_sent),
                             hint=self.refusal_hints.get((command, int(params[1])), ""))
