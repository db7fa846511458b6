"""The commander's state in PX4's uORB words, as v1.15+'s commander publishes it: ``VehicleStatus`` and
``VehicleControlMode`` (pure functions of the state; :mod:`plant.pixhawk.dds.telemetry` sends them).

* nav_state: the flown mode (VehicleStatus.msg NAVIGATION_STATE_*: MANUAL 0, ALTCTL 1, POSCTL 2, AUTO_LOITER 4
  = Hold, OFFBOARD 14, STAB 15, AUTO_LAND 18; TERMINATION 13 once terminated); ``nav_state_user_intention`` the
  selected one (OFFBOARD while a failsafe flies something else).
* VehicleControlMode (PX4 ``src/modules/commander/ModeUtil/control_mode.cpp`` + ``setpoint_types.cpp``): in
  OFFBOARD the first OffboardControlMode flag set in the order position, velocity, acceleration, attitude,
  body_rate, thrust_and_torque, direct_actuator chooses the controllers; ``direct_actuator`` enables *nothing*,
  so ``flag_control_allocation_enabled`` is false and ActuatorMotors/ActuatorServos drive the outputs;
  ``thrust_and_torque`` enables only the allocator; the manual and auto modes run rates, attitude, allocation
  (+ altitude/position for ALTCTL/POSCTL/AUTO); TERMINATION only ``flag_control_termination_enabled``.
  ``flag_multicopter_position_control_enabled``: rotary wing and any of altitude, climb rate, position,
  velocity, acceleration.
"""

from __future__ import annotations

from px4dds.types.constants import ArmingState, NavState

NAV_STATE_OF_MODE = {"MANUAL": NavState.MANUAL, "ALTCTL": NavState.ALTCTL, "POSCTL": NavState.POSCTL,
                     "OFFBOARD": NavState.OFFBOARD, "STABILIZED": NavState.STAB, "HOLD": NavState.AUTO_LOITER,
                     "LAND": NavState.AUTO_LAND}
MODE_OF_NAV_STATE = {int(v): k for k, v in NAV_STATE_OF_MODE.items()}
VALID_NAV_MASK = sum(1 << int(v) for v in NAV_STATE_OF_MODE.values())
VEHICLE_TYPE_ROTARY_WING, VEHICLE_TYPE_FIXED_WING = 1, 2  # VehicleStatus.msg
OFFBOARD_KINDS = ("position", "velocity", "acceleration", "attitude", "body_rate", "thrust_and_torque",
                  "direct_actuator")  # PX4's precedence (control_mode.cpp: an else-if chain)

_RATES_ATT_ALLOC = ("rates", "attitude", "allocation")
_BY_NAV = {
    NavState.MANUAL: ("manual",) + _RATES_ATT_ALLOC,
    NavState.STAB: ("manual",) + _RATES_ATT_ALLOC,
    NavState.ALTCTL: ("manual", "altitude", "climb_rate") + _RATES_ATT_ALLOC,
    NavState.POSCTL: ("manual", "altitude", "climb_rate", "position", "velocity") + _RATES_ATT_ALLOC,
    NavState.AUTO_LOITER: ("auto", "altitude", "climb_rate", "position", "velocity") + _RATES_ATT_ALLOC,
    NavState.AUTO_LAND: ("auto", "altitude", "climb_rate", "position", "velocity") + _RATES_ATT_ALLOC,
    NavState.TERMINATION: ("termination",),
}
_BY_OFFBOARD = {  # setpoint_types.cpp getControlMode, per offboard kind
    "position": ("position", "velocity", "altitude", "climb_rate") + _RATES_ATT_ALLOC,
    "velocity": ("velocity", "altitude", "climb_rate") + _RATES_ATT_ALLOC,
    "acceleration": ("velocity",) + _RATES_ATT_ALLOC,
    "attitude": _RATES_ATT_ALLOC,
    "body_rate": ("rates", "allocation"),
    "thrust_and_torque": ("allocation",),
    "direct_actuator": (),
}
_FLAG = {name: f"flag_control_{name}_enabled" for name in
         ("manual", "auto", "offboard", "position", "velocity", "altitude", "climb_rate", "acceleration",
          "attitude", "rates", "allocation", "termination")}


def offboard_kind(ocm) -> str | None:
    """The control level an OffboardControlMode selects (PX4's precedence), None if no flag is set. A v1.14
    ``actuator`` flag is thrust and torque (that release's meaning)."""
    for name in OFFBOARD_KINDS:
        if getattr(ocm, name, False):
            return name
    return "thrust_and_torque" if getattr(ocm, "actuator", False) else None


def nav_state(commander) -> int:
    return int(NavState.TERMINATION) if commander.terminated else int(NAV_STATE_OF_MODE[commander.mode])


def control_mode_fields(commander, kind: str | None, rotary_wing: bool) -> dict:
    """VehicleControlMode's fields for the flown mode and, in OFFBOARD, the latest offboard kind."""
    nav = nav_state(commander)
    if nav == NavState.OFFBOARD:
        on = ("offboard",) + _BY_OFFBOARD.get(kind, ())
    else:
        on = _BY_NAV.get(nav, ())
        if nav == NavState.MANUAL and not rotary_wing:
            on = ("manual", "allocation")
    fields = {flag: name in on for name, flag in _FLAG.items()}
    fields["flag_armed"] = commander.armed
    fields["flag_multicopter_position_control_enabled"] = rotary_wing and any(
        name in on for name in ("altitude", "climb_rate", "position", "velocity", "acceleration"))
    fields["source_id"] = nav
    return fields


def can_set_mask(commander, now_us: int) -> int:
    """The nav states a mode change could select now: disarmed any (PX4 v1.14+ UserModeIntention), armed not the
    RC modes (no RC here) and OFFBOARD only with a fresh offboard signal."""
    if commander.terminated:
        return 0
    if not commander.armed:
        return VALID_NAV_MASK
    mask = (1 << NavState.AUTO_LOITER) | (1 << NavState.AUTO_LAND)
    if commander.offboard_stream_ok(now_us):
        mask |= 1 << NavState.OFFBOARD
    return mask


def status_fields(commander, *, now_us: int, vehicle_type: int, system_type: int, system_id: int,
                  preflight_ok: bool, nav_since_us: int, armed_since_us: int, takeoff_us: int) -> dict:
    """VehicleStatus's fields (every message version has these; v4's two new ones are added by the caller)."""
    nav = nav_state(commander)
    intended = NavState.OFFBOARD if commander.offboard_selected else nav
    return dict(timestamp=now_us, armed_time=armed_since_us if commander.armed else 0, takeoff_time=takeoff_us,
                arming_state=int(ArmingState.ARMED if commander.armed else ArmingState.DISARMED),
                nav_state_timestamp=nav_since_us, nav_state_user_intention=int(intended), nav_state=nav,
                valid_nav_states_mask=VALID_NAV_MASK, can_set_nav_states_mask=can_set_mask(commander, now_us),
                vehicle_type=vehicle_type, failsafe=commander.failsafe, system_type=system_type,
                system_id=system_id, component_id=1, pre_flight_checks_pass=preflight_ok and not commander.terminated,
                power_input_valid=True)
