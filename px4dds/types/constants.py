"""Constants of the PX4 messages, as IntEnums (values from the .msg files named per class).

NavState and ArmingState: VehicleStatus.msg (v1.15 … release/1.18 agree on every value here).
VehicleCmd: VehicleCommand.msg (MAVLink MAV_CMD numbers). CmdResult: VehicleCommandAck.msg
(MAVLink MAV_RESULT). PoseFrame, VelocityFrame: VehicleOdometry.msg. Offboard mode for
DO_SET_MODE: param1 = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (1), param2 = PX4_CUSTOM_MAIN_MODE_OFFBOARD
(6, PX4 src/modules/commander/px4_custom_mode.h).
"""
from enum import IntEnum


class NavState(IntEnum):
    """VehicleStatus.nav_state."""

    MANUAL = 0
    ALTCTL = 1
    POSCTL = 2
    AUTO_MISSION = 3
    AUTO_LOITER = 4
    AUTO_RTL = 5
    POSITION_SLOW = 6
    ACRO = 10
    DESCEND = 12
    TERMINATION = 13
    OFFBOARD = 14
    STAB = 15
    AUTO_TAKEOFF = 17
    AUTO_LAND = 18
    AUTO_FOLLOW_TARGET = 19
    AUTO_PRECLAND = 20
    ORBIT = 21
    AUTO_VTOL_TAKEOFF = 22


class ArmingState(IntEnum):
    """VehicleStatus.arming_state (v1.15+; v1.14 had INIT/STANDBY/…)."""

    DISARMED = 1
    ARMED = 2


class VehicleCmd(IntEnum):
    """VehicleCommand.command values this project sends or answers."""

    NAV_RETURN_TO_LAUNCH = 20
    NAV_LAND = 21
    NAV_TAKEOFF = 22
    DO_SET_MODE = 176
    DO_FLIGHTTERMINATION = 185
    COMPONENT_ARM_DISARM = 400
    SET_NAV_STATE = 100001  # PX4-internal: param1 = nav_state


class CmdResult(IntEnum):
    """VehicleCommandAck.result (MAVLink MAV_RESULT)."""

    ACCEPTED = 0
    TEMPORARILY_REJECTED = 1
    DENIED = 2
    UNSUPPORTED = 3
    FAILED = 4
    IN_PROGRESS = 5
    CANCELLED = 6
    COMMAND_LONG_ONLY = 7
    COMMAND_INT_ONLY = 8
    UNSUPPORTED_MAV_FRAME = 9


class PoseFrame(IntEnum):
    """VehicleOdometry.pose_frame."""

    UNKNOWN = 0
    NED = 1
    FRD = 2


class VelocityFrame(IntEnum):
    """VehicleOdometry.velocity_frame."""

    UNKNOWN = 0
    NED = 1
    FRD = 2
    BODY_FRD = 3


ARMING_ACTION_DISARM = 0  # VehicleCommand param1 of COMPONENT_ARM_DISARM
ARMING_ACTION_ARM = 1
MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1  # DO_SET_MODE param1
PX4_CUSTOM_MAIN_MODE_OFFBOARD = 6  # DO_SET_MODE param2
