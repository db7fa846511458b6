"""PX4 facts the session needs: custom-mode packing and the vehicle status read from HEARTBEAT (the
:class:`~.interface.VehicleView` of the MAVLink session).

PX4 packs its flight mode into ``HEARTBEAT.custom_mode`` as ``main_mode << 16 | sub_mode << 24``
(``px4_custom_mode.h``; pymavlink's ``mavutil.interpret_px4_mode`` decodes it the same way), and
``MAV_CMD_DO_SET_MODE`` takes ``param1 = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED``, ``param2 = main mode``,
``param3 = sub mode``. Armed is ``base_mode & MAV_MODE_FLAG_SAFETY_ARMED``.
"""

from __future__ import annotations

from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

MAIN_MANUAL = 1
MAIN_ALTCTL = 2
MAIN_POSCTL = 3
MAIN_AUTO = 4
MAIN_ACRO = 5
MAIN_OFFBOARD = 6
MAIN_STABILIZED = 7
MAIN_RATTITUDE = 8

SUB_AUTO_READY = 1
SUB_AUTO_TAKEOFF = 2
SUB_AUTO_LOITER = 3
SUB_AUTO_MISSION = 4
SUB_AUTO_RTL = 5
SUB_AUTO_LAND = 6

_MAIN_NAMES = {1: "MANUAL", 2: "ALTCTL", 3: "POSCTL", 4: "AUTO", 5: "ACRO", 6: "OFFBOARD", 7: "STABILIZED",
               8: "RATTITUDE"}
_AUTO_NAMES = {1: "READY", 2: "TAKEOFF", 3: "LOITER", 4: "MISSION", 5: "RTL", 6: "LAND"}


def main_mode(custom_mode: int) -> int:
    return (custom_mode >> 16) & 0xFF


def sub_mode(custom_mode: int) -> int:
    return (custom_mode >> 24) & 0xFF


def pack_custom_mode(main: int, sub: int = 0) -> int:
    return ((main & 0xFF) << 16) | ((sub & 0xFF) << 24)


def mode_name(main: int, sub: int = 0) -> str:
    name = _MAIN_NAMES.get(main, f"MODE{main}")
    if main == MAIN_AUTO and sub:
        name += "." + _AUTO_NAMES.get(sub, str(sub))
    return name


@dataclass
class VehicleStatus:
    """What the session knows about the locked vehicle (updated from its HEARTBEAT/EXTENDED_SYS_STATE)."""

    system_id: int | None = None
    component_id: int | None = None
    mav_type: int = 0
    autopilot: int = 0
    base_mode: int = 0
    custom_mode: int = 0
    system_status: int = 0
    landed_state: int = mavlink.MAV_LANDED_STATE_UNDEFINED
    heartbeats: int = 0
    last_heartbeat_s: float = 0.0  # time.monotonic() of the latest HEARTBEAT

    @property
    def locked(self) -> bool:
        return self.system_id is not None

    @property
    def armed(self) -> bool:
        return bool(self.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)

    @property
    def main_mode(self) -> int:
        return main_mode(self.custom_mode)

    @property
    def sub_mode(self) -> int:
        return sub_mode(self.custom_mode)

    @property
    def offboard(self) -> bool:
        """In OFFBOARD (PX4 main mode 6)."""
        return main_mode(self.custom_mode) == MAIN_OFFBOARD

    @property
    def mode(self) -> str:
        return mode_name(self.main_mode, self.sub_mode)

    @property
    def on_ground(self) -> bool:
        return self.landed_state == mavlink.MAV_LANDED_STATE_ON_GROUND

    @property
    def landed_state_known(self) -> bool:
        """Whether the vehicle has reported its landed state (EXTENDED_SYS_STATE) at all."""
        return self.landed_state != mavlink.MAV_LANDED_STATE_UNDEFINED

    def __str__(self) -> str:
        return (f"system {self.system_id} component {self.component_id}, "
                f"{'armed' if self.armed else 'disarmed'}, mode {self.mode}")
