"""Commands over DDS: ``VehicleCommand`` → ``VehicleCommandAck``, with the MAVLink link's retries and errors,
and the actions built on them (arm, disarm, modes), confirmed from ``VehicleStatus``.

PX4's uxrce_dds_client hands ``fmu/in/vehicle_command`` to commander like a COMMAND_LONG; the answer is
``fmu/out/vehicle_command_ack`` with MAV_RESULT numbers (VehicleCommandAck.msg), so a refusal is the same
:class:`~..errors.CommandDenied` and silence the same :class:`~..errors.CommandTimeout` as over MAVLink
(0.5 s, 3 retransmissions with ``confirmation`` incremented; IN_PROGRESS extends the wait). Sent with
``target_system/component`` 1/1, ``source_system/component`` our 245/191, ``from_external = true``
(DDS-CONTRACT 6); ``timestamp`` = the latest state's time. PX4 writes acks transient-local: an ack that was
waiting for us when we joined belongs to somebody else's command (counted ``acks_stale``, dropped).

DO_SET_MODE (176): param1 = 1 (custom mode), param2 = PX4 main mode, param3 = sub mode
(px4_custom_mode.h); confirmed by ``nav_state`` (OFFBOARD 14, AUTO.LOITER 4, AUTO.LAND 18).
COMPONENT_ARM_DISARM (400): param1 1/0, param2 21196 to force; confirmed by ``arming_state``.
"""

from __future__ import annotations

import time

from px4dds.types.constants import NavState, VehicleCmd

from .. import px4
from ..errors import CommandDenied, CommandTimeout, ConfirmationTimeout

OUR_SYSTEM, OUR_COMPONENT = 245, 191
FORCE_MAGIC = 21196
ACCEPTED, IN_PROGRESS = 0, 5
NAV_STATE_OF_MODE = {(px4.MAIN_OFFBOARD, 0): NavState.OFFBOARD, (px4.MAIN_AUTO, px4.SUB_AUTO_LOITER): NavState.AUTO_LOITER,
                     (px4.MAIN_AUTO, px4.SUB_AUTO_LAND): NavState.AUTO_LAND, (px4.MAIN_POSCTL, 0): NavState.POSCTL,
                     (px4.MAIN_AUTO, px4.SUB_AUTO_RTL): NavState.AUTO_RTL}
OFFBOARD_HINT = ("PX4 v1.15+ enters OFFBOARD only while OffboardControlMode arrives fresher than COM_OF_LOSS_T "
                 "(commander offboardCheck.cpp) and the vehicle passes its mode checks (a valid local position "
                 "estimate, armed or arming allowed); check the vehicle's messages and QGroundControl")


class DdsCommands:
    """Owns the acks received and not claimed yet; arm/disarm/set_mode on top."""

    def __init__(self, core, states):
        self._core, self._states = core, states
        self._cmd_cls = core.url.message_set.idl("vehicle_command")
        self._acks: dict[int, object] = {}
        self._sent_any = False
        core.subscribe("vehicle_command_ack", self._on_ack)

    def _on_ack(self, ack, arrival_ns: int) -> None:
        st = self._core.stats
        st.acks_in += 1
        if not self._sent_any:
            st.acks_stale += 1
            return
        if ack.target_system in (0, OUR_SYSTEM):
            self._acks[ack.command] = ack

    def command(self, command: int, *params: float, timeout_s: float = 0.5, retries: int = 3,
                in_progress_timeout_s: float = 3.0):
        core = self._core
        if not core.vehicle.locked:
            raise px4_not_connected(core)
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        core.receive()  # what is queued (e.g. an old transient-local ack) is not an answer to this
        self._sent_any = True
        self._acks.pop(command, None)
        core.stats.commands += 1
        latest = self._states.latest
        for attempt in range(retries + 1):
            if attempt:
                core.stats.command_retries += 1
            core.write("vehicle_command", self._cmd_cls(
                timestamp=latest.time_us if latest is not None else 0, param1=p[0], param2=p[1], param3=p[2],
                param4=p[3], param5=p[4], param6=p[5], param7=p[6], command=command, target_system=1,
                target_component=1, source_system=OUR_SYSTEM, source_component=OUR_COMPONENT,
                confirmation=min(attempt, 255), from_external=True))
            wait, in_progress = timeout_s, False
            while core.wait_for(lambda: command in self._acks, wait):
                ack = self._acks.pop(command)
                if ack.result == ACCEPTED:
                    return ack
                if ack.result != IN_PROGRESS:
                    hint = OFFBOARD_HINT if (command, int(p[1])) == (VehicleCmd.DO_SET_MODE, px4.MAIN_OFFBOARD) else ""
                    raise CommandDenied(command, ack.result, ack.result_param1, ack.result_param2, hint=hint)
                wait, in_progress = in_progress_timeout_s, True
            if in_progress:
                raise CommandTimeout(command, attempt + 1, in_progress_timeout_s)
        raise CommandTimeout(command, retries + 1, timeout_s)

    # ------------------------------------------------------------------ actions

    def arm(self, *, force: bool = False, confirm_timeout_s: float = 3.0, **options) -> None:
        v = self._core.vehicle
        self.command(VehicleCmd.COMPONENT_ARM_DISARM, 1, FORCE_MAGIC if force else 0, **options)
        self._confirm(lambda: v.armed, confirm_timeout_s, "arming")

    def disarm(self, *, force: bool = False, confirm_timeout_s: float = 3.0, **options) -> None:
        v = self._core.vehicle
        self.command(VehicleCmd.COMPONENT_ARM_DISARM, 0, FORCE_MAGIC if force else 0, **options)
        self._confirm(lambda: not v.armed, confirm_timeout_s, "disarming")

    def set_mode(self, main: int, sub: int = 0, *, confirm_timeout_s: float = 3.0, **options) -> None:
        self.command(VehicleCmd.DO_SET_MODE, 1, main, sub, **options)
        want = NAV_STATE_OF_MODE.get((main, sub))
        v = self._core.vehicle
        self._confirm(lambda: want is None or v.nav_state == want, confirm_timeout_s, f"mode {px4.mode_name(main, sub)}")

    def _confirm(self, predicate, timeout_s: float, what: str) -> None:
        core = self._core
        if not core.wait_for(predicate, timeout_s):
            raise ConfirmationTimeout(f"{core.url.text}: {what} was accepted, but after {timeout_s:g} s "
                                      f"VehicleStatus still says: {core.vehicle}")


def px4_not_connected(core):
    from ..errors import LinkError

    return LinkError(f"{core.url.text}: not connected to a vehicle yet (call connect())")
