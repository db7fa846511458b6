"""VehicleStatus, whose layout changes from release to release, one struct per message version.

Serialized like the other PX4 structs (XCDR1, .msg declaration order, see messages.py). Sources,
PX4/PX4-Autopilot:
  V0: msg/VehicleStatus.msg at v1.15 (no MESSAGE_VERSION; docs.px4.io/v1.15/en/msg_docs/VehicleStatus)
      = msg/px4_msgs_old/msg/VehicleStatusV0.msg (MESSAGE_VERSION 0). Topic vehicle_status.
  V1: msg/versioned/VehicleStatus.msg at v1.16 (docs.px4.io/v1.16: MESSAGE_VERSION = 1)
      = msg/px4_msgs_old/msg/VehicleStatusV1.msg. V0 minus avoidance_system_required/_valid.
      Topic vehicle_status_v1.
  V4: msg/versioned/VehicleStatus.msg on release/1.18 (docs.px4.io/v1.18 keeps V0…V3 as old
      versions) = docs/en/msg_docs/VehicleStatusV4.md on main. Adds nav_state_display and
      accepts_offboard_setpoints, drops failure_detector_status, adds
      traffic_avoidance_system_present. Topic vehicle_status_v4.
V2 and V3 (between v1.16 and 1.18) and V5 (PX4 main after 1.18: system_id becomes uint32) are
not modelled; version detection names them.
"""
from dataclasses import dataclass

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.annotations import final
from cyclonedds.idl.types import uint8, uint16, uint32, uint64

from px4dds.types.messages import dds_type_name

TYPE_NAME = dds_type_name("VehicleStatus")


@dataclass
@final
class VehicleStatusV0(IdlStruct, typename=TYPE_NAME):
    """Message version 0: PX4 v1.15 (unversioned topic vehicle_status)."""

    timestamp: uint64 = 0
    armed_time: uint64 = 0
    takeoff_time: uint64 = 0
    arming_state: uint8 = 0
    latest_arming_reason: uint8 = 0
    latest_disarming_reason: uint8 = 0
    nav_state_timestamp: uint64 = 0
    nav_state_user_intention: uint8 = 0
    nav_state: uint8 = 0
    executor_in_charge: uint8 = 0
    valid_nav_states_mask: uint32 = 0
    can_set_nav_states_mask: uint32 = 0
    failure_detector_status: uint16 = 0
    hil_state: uint8 = 0
    vehicle_type: uint8 = 0
    failsafe: bool = False
    failsafe_and_user_took_over: bool = False
    failsafe_defer_state: uint8 = 0
    gcs_connection_lost: bool = False
    gcs_connection_lost_counter: uint8 = 0
    high_latency_data_link_lost: bool = False
    is_vtol: bool = False
    is_vtol_tailsitter: bool = False
    in_transition_mode: bool = False
    in_transition_to_fw: bool = False
    system_type: uint8 = 0
    system_id: uint8 = 0
    component_id: uint8 = 0
    safety_button_available: bool = False
    safety_off: bool = False
    power_input_valid: bool = False
    usb_connected: bool = False
    open_drone_id_system_present: bool = False
    open_drone_id_system_healthy: bool = False
    parachute_system_present: bool = False
    parachute_system_healthy: bool = False
    avoidance_system_required: bool = False
    avoidance_system_valid: bool = False
    rc_calibration_in_progress: bool = False
    calibration_enabled: bool = False
    pre_flight_checks_pass: bool = False


@dataclass
@final
class VehicleStatusV1(IdlStruct, typename=TYPE_NAME):
    """Message version 1: PX4 v1.16 (topic vehicle_status_v1)."""

    timestamp: uint64 = 0
    armed_time: uint64 = 0
    takeoff_time: uint64 = 0
    arming_state: uint8 = 0
    latest_arming_reason: uint8 = 0
    latest_disarming_reason: uint8 = 0
    nav_state_timestamp: uint64 = 0
    nav_state_user_intention: uint8 = 0
    nav_state: uint8 = 0
    executor_in_charge: uint8 = 0
    valid_nav_states_mask: uint32 = 0
    can_set_nav_states_mask: uint32 = 0
    failure_detector_status: uint16 = 0
    hil_state: uint8 = 0
    vehicle_type: uint8 = 0
    failsafe: bool = False
    failsafe_and_user_took_over: bool = False
    failsafe_defer_state: uint8 = 0
    gcs_connection_lost: bool = False
    gcs_connection_lost_counter: uint8 = 0
    high_latency_data_link_lost: bool = False
    is_vtol: bool = False
    is_vtol_tailsitter: bool = False
    in_transition_mode: bool = False
    in_transition_to_fw: bool = False
    system_type: uint8 = 0
    system_id: uint8 = 0
    component_id: uint8 = 0
    safety_button_available: bool = False
    safety_off: bool = False
    power_input_valid: bool = False
    usb_connected: bool = False
    open_drone_id_system_present: bool = False
    open_drone_id_system_healthy: bool = False
    parachute_system_present: bool = False
    parachute_system_healthy: bool = False
    rc_calibration_in_progress: bool = False
    calibration_enabled: bool = False
    pre_flight_checks_pass: bool = False


@dataclass
@final
class VehicleStatusV4(IdlStruct, typename=TYPE_NAME):
    """Message version 4: PX4 release/1.18 (topic vehicle_status_v4)."""

    timestamp: uint64 = 0
    armed_time: uint64 = 0
    takeoff_time: uint64 = 0
    arming_state: uint8 = 0
    latest_arming_reason: uint8 = 0
    latest_disarming_reason: uint8 = 0
    nav_state_timestamp: uint64 = 0
    nav_state_user_intention: uint8 = 0
    nav_state: uint8 = 0
    executor_in_charge: uint8 = 0
    nav_state_display: uint8 = 0
    accepts_offboard_setpoints: bool = False
    valid_nav_states_mask: uint32 = 0
    can_set_nav_states_mask: uint32 = 0
    hil_state: uint8 = 0
    vehicle_type: uint8 = 0
    failsafe: bool = False
    failsafe_and_user_took_over: bool = False
    failsafe_defer_state: uint8 = 0
    gcs_connection_lost: bool = False
    gcs_connection_lost_counter: uint8 = 0
    high_latency_data_link_lost: bool = False
    is_vtol: bool = False
    is_vtol_tailsitter: bool = False
    in_transition_mode: bool = False
    in_transition_to_fw: bool = False
    system_type: uint8 = 0
    system_id: uint8 = 0
    component_id: uint8 = 0
    safety_button_available: bool = False
    safety_off: bool = False
    power_input_valid: bool = False
    usb_connected: bool = False
    open_drone_id_system_present: bool = False
    open_drone_id_system_healthy: bool = False
    parachute_system_present: bool = False
    parachute_system_healthy: bool = False
    traffic_avoidance_system_present: bool = False
    rc_calibration_in_progress: bool = False
    calibration_enabled: bool = False
    pre_flight_checks_pass: bool = False
