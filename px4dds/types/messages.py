"""PX4 uORB messages (all but VehicleStatus) as Cyclone DDS IDL structs.

Wire form: each struct is ``@final`` and is written with XCDR1 (plain CDR, little-endian), the
form PX4's uxrce_dds_client produces: its generated ``ucdr_serialize_<msg>`` copies the uORB
fields one by one, in .msg declaration order, each aligned to its own size (at most 8)
(PX4-Autopilot ``Tools/msg/templates/ucdr/msg.h.em``; older ``msg/templates/ucdr/msg.h.em`` does
the same). It is not a memcpy of the C struct, whose fields uORB sorts by size. The DDS type name
is ``px4_msgs::msg::dds_::<Msg>_`` (``generate_dds_topics.py``: ``::msg::`` -> ``::msg::dds_::``
plus ``_``).

Sources (PX4/PX4-Autopilot, field lists; MESSAGE_VERSION from docs.px4.io/<release>/msg_docs):
  v1.15: msg/<Msg>.msg (no MESSAGE_VERSION; versioning arrived in v1.16, PR #24113)
  v1.16 / v1.17: msg/versioned/<Msg>.msg, MESSAGE_VERSION 0 for every struct here
  release/1.18: same layouts; ActuatorServos v1 (15 controls), VehicleCommandAck v1
    (layout unchanged, topic vehicle_command_ack_v1)
Each class says which sets use it; px4dds.types.sets maps sets to classes and versions.
"""
from dataclasses import dataclass, field

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.annotations import final
from cyclonedds.idl.types import array, float32, float64, int8, int32, uint8, uint16, uint32, uint64

DDS_PREFIX = "px4_msgs::msg::dds_::"


def dds_type_name(message: str) -> str:
    """DDS type name PX4's agent registers for a uORB message, e.g. 'ActuatorMotors'."""
    return f"{DDS_PREFIX}{message}_"


def _nans(n: int):
    """Dataclass default: n NaNs (PX4's 'output off' / 'invalid' value)."""
    return field(default_factory=lambda: [float("nan")] * n)


def _zeros(n: int):
    """Dataclass default: n zeros."""
    return field(default_factory=lambda: [0.0] * n)


@dataclass
@final
class ActuatorMotors(IdlStruct, typename=dds_type_name("ActuatorMotors")):
    """Normalised motor thrust 0…1 (−1…1 if reversible), NaN = motor off. All sets; 68 bytes."""

    timestamp: uint64 = 0
    timestamp_sample: uint64 = 0
    reversible_flags: uint16 = 0
    control: array[float32, 12] = _nans(12)



@dataclass
@final
class ActuatorServos8(IdlStruct, typename=dds_type_name("ActuatorServos")):
    """Servo setpoints −1…1, NaN = disarmed; 8 controls (v1.15, v1.16/v1.17: version 0)."""

    timestamp: uint64 = 0
    timestamp_sample: uint64 = 0
    control: array[float32, 8] = _nans(8)



@dataclass
@final
class ActuatorServos15(IdlStruct, typename=dds_type_name("ActuatorServos")):
    """Servo setpoints −1…1, NaN = disarmed; 15 controls (release/1.18: version 1)."""

    timestamp: uint64 = 0
    timestamp_sample: uint64 = 0
    control: array[float32, 15] = _nans(15)



@dataclass
@final
class OffboardControlMode(IdlStruct, typename=dds_type_name("OffboardControlMode")):
    """Offboard heartbeat and the one control level in use (v1.15 … 1.18, unversioned).

    thrust_and_torque and direct_actuator came with PR #22222 (v1.15); v1.14 had one
    ``actuator`` flag instead (see OffboardControlModeV114).
    """

    timestamp: uint64 = 0
    position: bool = False
    velocity: bool = False
    acceleration: bool = False
    attitude: bool = False
    body_rate: bool = False
    thrust_and_torque: bool = False
    direct_actuator: bool = False


@dataclass
@final
class OffboardControlModeV114(IdlStruct, typename=dds_type_name("OffboardControlMode")):
    """v1.14 layout (before PR #22222): six flags, ``actuator`` last. For v1.14 test doubles."""

    timestamp: uint64 = 0
    position: bool = False
    velocity: bool = False
    acceleration: bool = False
    attitude: bool = False
    body_rate: bool = False
    actuator: bool = False


@dataclass
@final
class VehicleThrustSetpoint(IdlStruct, typename=dds_type_name("VehicleThrustSetpoint")):
    """Normalised thrust −1…1 along body FRD x, y, z (unversioned in every set)."""

    timestamp: uint64 = 0
    timestamp_sample: uint64 = 0
    xyz: array[float32, 3] = _zeros(3)



@dataclass
@final
class VehicleTorqueSetpoint(IdlStruct, typename=dds_type_name("VehicleTorqueSetpoint")):
    """Normalised torque −1…1 about body FRD x, y, z (unversioned in every set)."""

    timestamp: uint64 = 0
    timestamp_sample: uint64 = 0
    xyz: array[float32, 3] = _zeros(3)



@dataclass
@final
class VehicleOdometry(IdlStruct, typename=dds_type_name("VehicleOdometry")):
    """Estimated state; q is Hamilton w,x,y,z body->reference; NaN = invalid. Version 0 (all sets)."""

    timestamp: uint64 = 0
    timestamp_sample: uint64 = 0
    pose_frame: uint8 = 0
    position: array[float32, 3] = _nans(3)
    q: array[float32, 4] = _nans(4)
    velocity_frame: uint8 = 0
    velocity: array[float32, 3] = _nans(3)
    angular_velocity: array[float32, 3] = _nans(3)
    position_variance: array[float32, 3] = _nans(3)
    orientation_variance: array[float32, 3] = _nans(3)
    velocity_variance: array[float32, 3] = _nans(3)
    reset_counter: uint8 = 0
    quality: int8 = 0



@dataclass
@final
class VehicleCommand(IdlStruct, typename=dds_type_name("VehicleCommand")):
    """A MAVLink-style command (COMMAND_LONG/INT). source_component is uint16 since v1.15."""

    timestamp: uint64 = 0
    param1: float32 = 0.0
    param2: float32 = 0.0
    param3: float32 = 0.0
    param4: float32 = 0.0
    param5: float64 = 0.0
    param6: float64 = 0.0
    param7: float32 = 0.0
    command: uint32 = 0
    target_system: uint8 = 0
    target_component: uint8 = 0
    source_system: uint8 = 0
    source_component: uint16 = 0
    confirmation: uint8 = 0
    from_external: bool = False


@dataclass
@final
class VehicleCommandAck(IdlStruct, typename=dds_type_name("VehicleCommandAck")):
    """The answer to a VehicleCommand (MAVLink COMMAND_ACK). Same layout in every set."""

    timestamp: uint64 = 0
    command: uint32 = 0
    result: uint8 = 0
    result_param1: uint8 = 0
    result_param2: int32 = 0
    target_system: uint8 = 0
    target_component: uint16 = 0
    from_external: bool = False


@dataclass
@final
class VehicleControlMode(IdlStruct, typename=dds_type_name("VehicleControlMode")):
    """Which PX4 controllers run; flag_control_allocation_enabled is False under direct_actuator.

    Layout of v1.15 … release/1.18 (version 0 from v1.16). PX4 main has since changed it
    (see px4dds/README.md); version detection does not rely on it.
    """

    timestamp: uint64 = 0
    flag_armed: bool = False
    flag_multicopter_position_control_enabled: bool = False
    flag_control_manual_enabled: bool = False
    flag_control_auto_enabled: bool = False
    flag_control_offboard_enabled: bool = False
    flag_control_position_enabled: bool = False
    flag_control_velocity_enabled: bool = False
    flag_control_altitude_enabled: bool = False
    flag_control_climb_rate_enabled: bool = False
    flag_control_acceleration_enabled: bool = False
    flag_control_attitude_enabled: bool = False
    flag_control_rates_enabled: bool = False
    flag_control_allocation_enabled: bool = False
    flag_control_termination_enabled: bool = False
    source_id: uint8 = 0


@dataclass
@final
class VehicleLandDetected(IdlStruct, typename=dds_type_name("VehicleLandDetected")):
    """The land detector's state (topic vehicle_land_detected, unversioned; MESSAGE_VERSION 0 from
    v1.16). Same 12 flags in v1.14 … release/1.18 (docs.px4.io/v1.14, /v1.15, /v1.18 msg_docs);
    bridged at 5 Hz by dds_topics.yaml (docs.px4.io/v1.17 and main middleware/dds_topics)."""

    timestamp: uint64 = 0
    freefall: bool = False
    ground_contact: bool = False
    maybe_landed: bool = False
    landed: bool = False
    in_ground_effect: bool = False
    in_descend: bool = False
    has_low_throttle: bool = False
    vertical_movement: bool = False
    horizontal_movement: bool = False
    rotational_movement: bool = False
    close_to_ground_or_skipped_check: bool = False
    at_rest: bool = False
