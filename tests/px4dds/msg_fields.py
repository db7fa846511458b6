"""The field declarations of PX4's .msg files, per message version, and the byte layout PX4 puts
on the wire for them, computed here independently of px4dds.

Field lines are PX4's (constants and comments dropped). Sources, PX4/PX4-Autopilot:
  ActuatorMotors, ActuatorServos (8 / 15), OffboardControlMode, VehicleThrustSetpoint,
  VehicleTorqueSetpoint, VehicleOdometry, VehicleCommand, VehicleCommandAck, VehicleControlMode:
  msg/*.msg (v1.15) and msg/versioned/*.msg (v1.16 … release/1.18), checked against
  docs.px4.io/<v1.15|v1.16|v1.18>/en/msg_docs/<Msg>.
  VehicleStatus v0 / v1: msg/px4_msgs_old/msg/VehicleStatusV0.msg, VehicleStatusV1.msg;
  v4: docs/en/msg_docs/VehicleStatusV4.md. OffboardControlMode v1.14: PR #22222 (before it).

Wire rule (Tools/msg/templates/ucdr/msg.h.em): fields in declaration order, each at the next
offset that is a multiple of its element size (max 8), no trailing padding. That is the natural
C alignment of a struct declared in .msg order (not uORB's size-sorted C struct).
"""
import struct

SIZES = {"bool": 1, "uint8": 1, "int8": 1, "uint16": 2, "int16": 2, "uint32": 4, "int32": 4,
         "float32": 4, "uint64": 8, "int64": 8, "float64": 8}
FORMATS = {"bool": "?", "uint8": "B", "int8": "b", "uint16": "H", "int16": "h", "uint32": "I",
           "int32": "i", "float32": "f", "uint64": "Q", "int64": "q", "float64": "d"}

MSG = {
    "ActuatorMotors": """uint64 timestamp
uint64 timestamp_sample
uint16 reversible_flags
float32[12] control""",
    "ActuatorServos8": """uint64 timestamp
uint64 timestamp_sample
float32[8] control""",
    "ActuatorServos15": """uint64 timestamp
uint64 timestamp_sample
float32[15] control""",
    "OffboardControlMode": """uint64 timestamp
bool position
bool velocity
bool acceleration
bool attitude
bool body_rate
bool thrust_and_torque
bool direct_actuator""",
    "OffboardControlModeV114": """uint64 timestamp
bool position
bool velocity
bool acceleration
bool attitude
bool body_rate
bool actuator""",
    "VehicleThrustSetpoint": """uint64 timestamp
uint64 timestamp_sample
float32[3] xyz""",
    "VehicleTorqueSetpoint": """uint64 timestamp
uint64 timestamp_sample
float32[3] xyz""",
    "VehicleOdometry": """uint64 timestamp
uint64 timestamp_sample
uint8 pose_frame
float32[3] position
float32[4] q
uint8 velocity_frame
float32[3] velocity
float32[3] angular_velocity
float32[3] position_variance
float32[3] orientation_variance
float32[3] velocity_variance
uint8 reset_counter
int8 quality""",
    "VehicleCommand": """uint64 timestamp
float32 param1
float32 param2
float32 param3
float32 param4
float64 param5
float64 param6
float32 param7
uint32 command
uint8 target_system
uint8 target_component
uint8 source_system
uint16 source_component
uint8 confirmation
bool from_external""",
    "VehicleCommandAck": """uint64 timestamp
uint32 command
uint8 result
uint8 result_param1
int32 result_param2
uint8 target_system
uint16 target_component
bool from_external""",
    "VehicleControlMode": """uint64 timestamp
bool flag_armed
bool flag_multicopter_position_control_enabled
bool flag_control_manual_enabled
bool flag_control_auto_enabled
bool flag_control_offboard_enabled
bool flag_control_position_enabled
bool flag_control_velocity_enabled
bool flag_control_altitude_enabled
bool flag_control_climb_rate_enabled
bool flag_control_acceleration_enabled
bool flag_control_attitude_enabled
bool flag_control_rates_enabled
bool flag_control_allocation_enabled
bool flag_control_termination_enabled
uint8 source_id""",
    "VehicleLandDetected": """uint64 timestamp
bool freefall
bool ground_contact
bool maybe_landed
bool landed
bool in_ground_effect
bool in_descend
bool has_low_throttle
bool vertical_movement
bool horizontal_movement
bool rotational_movement
bool close_to_ground_or_skipped_check
bool at_rest""",
}

_STATUS_HEAD = """uint64 timestamp
uint64 armed_time
uint64 takeoff_time
uint8 arming_state
uint8 latest_arming_reason
uint8 latest_disarming_reason
uint64 nav_state_timestamp
uint8 nav_state_user_intention
uint8 nav_state
uint8 executor_in_charge
"""
_STATUS_MID = """uint8 hil_state
uint8 vehicle_type
bool failsafe
bool failsafe_and_user_took_over
uint8 failsafe_defer_state
bool gcs_connection_lost
uint8 gcs_connection_lost_counter
bool high_latency_data_link_lost
bool is_vtol
bool is_vtol_tailsitter
bool in_transition_mode
bool in_transition_to_fw
uint8 system_type
uint8 system_id
uint8 component_id
bool safety_button_available
bool safety_off
bool power_input_valid
bool usb_connected
bool open_drone_id_system_present
bool open_drone_id_system_healthy
bool parachute_system_present
bool parachute_system_healthy
"""
_STATUS_TAIL = """bool rc_calibration_in_progress
bool calibration_enabled
bool pre_flight_checks_pass"""
_MASKS = "uint32 valid_nav_states_mask\nuint32 can_set_nav_states_mask\n"
MSG["VehicleStatusV0"] = (_STATUS_HEAD + _MASKS + "uint16 failure_detector_status\n" + _STATUS_MID
                          + "bool avoidance_system_required\nbool avoidance_system_valid\n"
                          + _STATUS_TAIL)
MSG["VehicleStatusV1"] = (_STATUS_HEAD + _MASKS + "uint16 failure_detector_status\n" + _STATUS_MID
                          + _STATUS_TAIL)
MSG["VehicleStatusV4"] = (_STATUS_HEAD + "uint8 nav_state_display\nbool accepts_offboard_setpoints\n"
                          + _MASKS + _STATUS_MID + "bool traffic_avoidance_system_present\n"
                          + _STATUS_TAIL)

# (set, topic base name) -> key in MSG: what each PX4 release puts on that topic
EXPECTED = {}
for _set in ("1.15", "1.16", "1.18"):
    for _topic, _msg in (("actuator_motors", "ActuatorMotors"),
                         ("offboard_control_mode", "OffboardControlMode"),
                         ("vehicle_thrust_setpoint", "VehicleThrustSetpoint"),
                         ("vehicle_torque_setpoint", "VehicleTorqueSetpoint"),
                         ("vehicle_odometry", "VehicleOdometry"),
                         ("vehicle_command", "VehicleCommand"),
                         ("vehicle_command_ack", "VehicleCommandAck"),
                         ("vehicle_control_mode", "VehicleControlMode"),
                         ("vehicle_land_detected", "VehicleLandDetected")):
        EXPECTED[(_set, _topic)] = _msg
EXPECTED.update({("1.15", "actuator_servos"): "ActuatorServos8",
                 ("1.16", "actuator_servos"): "ActuatorServos8",
                 ("1.18", "actuator_servos"): "ActuatorServos15",
                 ("1.15", "vehicle_status"): "VehicleStatusV0",
                 ("1.16", "vehicle_status"): "VehicleStatusV1",
                 ("1.18", "vehicle_status"): "VehicleStatusV4",
                 ("1.14", "offboard_control_mode"): "OffboardControlModeV114"})


def fields(message: str) -> list[tuple[str, str, int]]:
    """(name, element type, count) per field, in declaration order."""
    result = []
    for line in MSG[message].splitlines():
        decl, name = line.split()
        elem, _, count = decl.partition("[")
        result.append((name, elem, int(count.rstrip("]")) if count else 1))
    return result


def layout(message: str) -> tuple[list[tuple[str, str, int, int]], int]:
    """([(name, element type, count, offset)], total size) by the wire rule above."""
    offset, out = 0, []
    for name, elem, count in fields(message):
        size = SIZES[elem]
        offset += (-offset) % size
        out.append((name, elem, count, offset))
        offset += size * count
    return out, offset


def read_field(payload: bytes, elem: str, count: int, offset: int):
    """The value(s) at one field's offset, little-endian."""
    values = struct.unpack_from("<" + FORMATS[elem] * count, payload, offset)
    return list(values) if count > 1 else values[0]
