"""``VehicleCommand`` → the commander → one ``VehicleCommandAck``, as PX4 v1.15+'s ``Commander::handle_command``
(src/modules/commander/Commander.cpp) answers a command that uxrce_dds_client brought in.

* Only commands for our system (MAV_SYS_ID) and component 1, or broadcast (0), are handled; others are not
  answered (commander returns false) and are counted.
* COMPONENT_ARM_DISARM (400): ``lround(param1)`` 1 arms, 0 disarms (``lround(param2) == 21196`` forces a disarm
  in the air); anything else is UNSUPPORTED (commander's default result). Refused → TEMPORARILY_REJECTED.
* DO_SET_MODE (176) with MAV_MODE_FLAG_CUSTOM_MODE_ENABLED in param1: PX4 main mode param2 / sub mode param3
  (px4_custom_mode.h; OFFBOARD 6, AUTO 4 + LOITER 3 / LAND 6, MANUAL 1, ALTCTL 2, POSCTL 3, STABILIZED 7).
  Refused → TEMPORARILY_REJECTED (UserModeIntention: any mode while disarmed; armed, only a mode that can run —
  OFFBOARD needs a fresh offboard signal, the RC modes RC). A mode this vehicle cannot fly (mission, return,
  takeoff, acro, ...) is DENIED here; PX4 would fly it.
* SET_NAV_STATE (100001, "used from ROS"): param1 is the nav state; refused → TEMPORARILY_REJECTED.
* NAV_LAND (21) → Land. DO_FLIGHTTERMINATION (185): param1 > 0.5 terminates when armed; disarmed, or param1 ≤
  0.5, DENIED.
* Anything else: UNSUPPORTED. A NaN parameter where a whole number is needed names nothing: refused the same way.

The ack: ``command``, ``result``, ``target_system/component`` = the command's source (answer_command),
``timestamp`` = vehicle time.
"""

from __future__ import annotations

import math

from px4dds.types.constants import CmdResult, VehicleCmd

from plant.pixhawk.commander import Result
from plant.pixhawk.dds.status import MODE_OF_NAV_STATE
from plant.pixhawk.mav_modes import mode_from_custom

FORCE_MAGIC = 21196
CUSTOM_MODE_ENABLED = 1


def _lround(x: float) -> int | None:
    """C's lroundf (halves away from zero); None for NaN or infinity."""
    if not math.isfinite(x):
        return None
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


class DdsCommands:
    """``commander``; ``clock.now_us``; ``ack(command, result, source_system, source_component)`` sends the ack;
    ``stats`` counts; ``log(text)``."""

    def __init__(self, *, commander, clock, ack, stats, system_id: int, log):
        self._commander, self._clock, self._ack, self._stats = commander, clock, ack, stats
        self._sysid, self._log = system_id, log
        self._handlers = {
            VehicleCmd.COMPONENT_ARM_DISARM: self._arm_disarm,
            VehicleCmd.DO_SET_MODE: self._set_mode,
            VehicleCmd.SET_NAV_STATE: self._set_nav_state,
            VehicleCmd.NAV_LAND: lambda cmd: self._select("LAND"),
            VehicleCmd.DO_FLIGHTTERMINATION: self._terminate,
        }

    def handle(self, cmd) -> None:
        st = self._stats
        if cmd.target_system not in (0, self._sysid) or cmd.target_component not in (0, 1):
            st.commands_wrong_target += 1
            return
        st.commands += 1
        handler = self._handlers.get(int(cmd.command))
        if handler is None:
            st.commands_unsupported += 1
            result = CmdResult.UNSUPPORTED
        else:
            result = handler(cmd)
        self._ack(int(cmd.command), int(result), int(cmd.source_system), int(cmd.source_component))

    def _select(self, mode: str) -> int:
        return _result(self._commander.select_mode(mode, self._clock.now_us))

    def _arm_disarm(self, cmd) -> int:
        action = _lround(float(cmd.param1))
        if action == 1:
            return _result(self._commander.arm(self._clock.now_us))
        if action == 0:
            return _result(self._commander.disarm(force=_lround(float(cmd.param2)) == FORCE_MAGIC))
        self._log(f"Unsupported ARM_DISARM param: {float(cmd.param1):.3f}")
        return CmdResult.UNSUPPORTED

    def _set_mode(self, cmd) -> int:
        base, main, sub = (float(cmd.param1), float(cmd.param2), float(cmd.param3))
        if not all(map(math.isfinite, (base, main, sub))) or not int(base) & CUSTOM_MODE_ENABLED:
            return CmdResult.DENIED
        mode = mode_from_custom(int(main), int(sub))
        if mode is None:
            self._log(f"Mode {int(main)}/{int(sub)} not supported by this vehicle")
            return CmdResult.DENIED
        return self._select(mode)

    def _set_nav_state(self, cmd) -> int:
        p = float(cmd.param1)
        mode = MODE_OF_NAV_STATE.get(int(p + 0.5)) if math.isfinite(p) else None
        return CmdResult.TEMPORARILY_REJECTED if mode is None else self._select(mode)

    def _terminate(self, cmd) -> int:
        if not float(cmd.param1) > 0.5 or not self._commander.armed:
            return CmdResult.DENIED
        return _result(self._commander.terminate())


def _result(r: Result) -> int:
    """The commander's Result as VehicleCommandAck.result (same numbers; DENIED for a mode it does not know)."""
    return int(r)
