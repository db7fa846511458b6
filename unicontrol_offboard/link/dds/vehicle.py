"""What the DDS link knows about the vehicle (the :class:`~..interface.VehicleView`) and how a
``VehicleOdometry`` becomes the controller's :class:`State` — pure, no I/O.

Status: ``VehicleStatus.nav_state`` and ``arming_state`` (px4dds.types.constants: the NavState and
ArmingState values of VehicleStatus.msg, v1.15 … release/1.18), the mode names those of the MAVLink
session (PX4's ``AUTO.LOITER`` …). Landed: ``VehicleLandDetected.landed`` when the vehicle bridges it
(every release's dds_topics.yaml does, 5 Hz), else unknown, as the MAVLink session without
EXTENDED_SYS_STATE. Allocation: ``VehicleControlMode.flag_control_allocation_enabled`` (False while PX4
flies OFFBOARD with direct_actuator), when the set has it.

Odometry (VehicleOdometry.msg; PX4's EKF2 publishes pose_frame NED, velocity_frame NED, q Hamilton
w,x,y,z body FRD → pose frame, angular_velocity body FRD): pose frames NED and FRD (earth-fixed, arbitrary
heading) are the inertial frame; velocity in NED/FRD is resolved in the body with ``frames.to_body``,
BODY_FRD is used as is; UNKNOWN frames are counted and dropped. NaN fields are handed on as a
non-finite state (counted) so that the runner's NaN failsafe sees them. The time is ``timestamp_sample``
(the estimate's own time; ``timestamp`` if 0), µs on the vehicle's clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from px4dds.types.constants import ArmingState, NavState, PoseFrame, VelocityFrame

from ...control.types import State
from ...frames import qnormalize, to_body

MODE_NAMES = {
    NavState.MANUAL: "MANUAL", NavState.ALTCTL: "ALTCTL", NavState.POSCTL: "POSCTL",
    NavState.AUTO_MISSION: "AUTO.MISSION", NavState.AUTO_LOITER: "AUTO.LOITER", NavState.AUTO_RTL: "AUTO.RTL",
    NavState.POSITION_SLOW: "POSCTL.SLOW", NavState.ACRO: "ACRO", NavState.DESCEND: "DESCEND",
    NavState.TERMINATION: "TERMINATION", NavState.OFFBOARD: "OFFBOARD", NavState.STAB: "STABILIZED",
    NavState.AUTO_TAKEOFF: "AUTO.TAKEOFF", NavState.AUTO_LAND: "AUTO.LAND",
    NavState.AUTO_FOLLOW_TARGET: "AUTO.FOLLOW_TARGET", NavState.AUTO_PRECLAND: "AUTO.PRECLAND",
    NavState.ORBIT: "ORBIT", NavState.AUTO_VTOL_TAKEOFF: "AUTO.VTOL_TAKEOFF",
}
_EARTH_VELOCITY = (VelocityFrame.NED, VelocityFrame.FRD)
_POSE = (PoseFrame.NED, PoseFrame.FRD)


@dataclass
class DdsVehicleView:
    """The latest VehicleStatus / VehicleLandDetected / VehicleControlMode of the locked vehicle."""

    nav_state: int | None = None
    arming_state: int = 0
    landed: bool | None = None  # None: the vehicle does not say (no VehicleLandDetected)
    allocation_enabled: bool | None = None
    statuses: int = 0
    last_status_s: float = 0.0  # time.monotonic() of the latest VehicleStatus

    @property
    def locked(self) -> bool:
        return self.statuses > 0

    @property
    def armed(self) -> bool:
        return self.arming_state == ArmingState.ARMED

    @property
    def offboard(self) -> bool:
        return self.nav_state == NavState.OFFBOARD

    @property
    def mode(self) -> str:
        if self.nav_state is None:
            return "UNKNOWN"
        return MODE_NAMES.get(self.nav_state, f"NAV_STATE{self.nav_state}")

    @property
    def on_ground(self) -> bool:
        return self.landed is True

    @property
    def landed_state_known(self) -> bool:
        return self.landed is not None

    def __str__(self) -> str:
        landed = {None: "landed state unknown", True: "on the ground", False: "in the air"}[self.landed]
        return f"PX4 over DDS, {'armed' if self.armed else 'disarmed'}, mode {self.mode}, {landed}"


def _unit_q(q) -> tuple[float, float, float, float]:
    try:
        return qnormalize(q)
    except ValueError:
        return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))  # NaN or zero: flagged as non-finite


class OdometryReader:
    """VehicleOdometry → State; counts ``unsupported_frames`` and ``nonfinite``."""

    def __init__(self):
        self.unsupported_frames = 0
        self.nonfinite = 0

    def state(self, odo) -> State | None:
        if odo.pose_frame not in _POSE:
            self.unsupported_frames += 1
            return None
        q = _unit_q(odo.q)
        v = odo.velocity
        if odo.velocity_frame in _EARTH_VELOCITY:
            v_b = to_body(q, v)
        elif odo.velocity_frame == VelocityFrame.BODY_FRD:
            v_b = (float(v[0]), float(v[1]), float(v[2]))
        else:
            self.unsupported_frames += 1
            return None
        p, w = odo.position, odo.angular_velocity
        p_i = (float(p[0]), float(p[1]), float(p[2]))
        omega = (float(w[0]), float(w[1]), float(w[2]))
        if not math.isfinite(sum(p_i) + sum(v_b) + sum(q) + sum(omega)):
            self.nonfinite += 1
        t_us = odo.timestamp_sample or odo.timestamp
        return State(p_i, tuple(float(x) for x in v_b), q, omega, t_us * 1e-6)
