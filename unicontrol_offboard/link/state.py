"""MAVLink state messages → the controller's :class:`~unicontrol_offboard.control.types.State` (pure, no I/O).

Sources, checked against the MAVLink common.xml that pymavlink ships:

* ``ODOMETRY`` (331) carries the full pose and twist, so each one completes a state on its own and drives the
  loop when the vehicle streams it. ``frame_id`` is the pose frame: ``LOCAL_NED`` (PX4's EKF2), or the NED
  frames of older PX4 (``ESTIM_NED``/``VISION_NED``/``MOCAP_NED``, now ``RESERVED_14..18``) and ``LOCAL_FRD``
  (earth-fixed, arbitrary heading) are accepted as the inertial frame. ``child_frame_id`` is the frame of the
  velocity and is read **on every message**: PX4 ≤ v1.13 sends ``BODY_FRD`` (velocity already rotated into the
  body), PX4 ≥ v1.14 sends the EKF's ``LOCAL_NED`` velocity. Body frames (``BODY_FRD``, and the deprecated
  ``BODY_NED``/``BODY_OFFSET_NED`` which the definitions say mean the same for velocity) are used as is,
  ``BODY_FLU`` (``RESERVED_13``) is flipped to FRD, earth frames are resolved in the body with
  ``frames.to_body(q, v)``. ``q`` is Hamilton, scalar first, body FRD → pose frame: the same convention as
  ``frames.py``, so it is only normalised. Rates are body rates.
* ``ATTITUDE_QUATERNION`` (31): q and body rates; with the latest ``LOCAL_POSITION_NED`` (32: p and v in NED)
  it completes a state when no ODOMETRY is streamed (``source="auto"``: the first ODOMETRY makes ODOMETRY the
  driver from then on).

``time_s`` is the message's own timestamp (``time_usec`` · 1e-6 or ``time_boot_ms`` · 1e-3).
"""

from __future__ import annotations

import math

from pymavlink.dialects.v20 import common as mavlink

from ..control.types import State
from ..frames import qnormalize, to_body

MSG_ODOMETRY = mavlink.MAVLINK_MSG_ID_ODOMETRY
MSG_ATTITUDE_QUATERNION = mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION
MSG_LOCAL_POSITION_NED = mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED

POSE_FRAMES_NED = frozenset({1, 14, 16, 18, 20})  # LOCAL_NED, MOCAP/VISION/ESTIM_NED (reserved now), LOCAL_FRD
VELOCITY_FRAMES_BODY_FRD = frozenset({8, 9, 12})  # BODY_NED, BODY_OFFSET_NED (both "same as BODY_FRD"), BODY_FRD
VELOCITY_FRAME_BODY_FLU = 13
VELOCITY_FRAMES_EARTH = frozenset({1, 7, 14, 16, 18, 20})  # NED-like earth frames, LOCAL_OFFSET_NED, LOCAL_FRD

SOURCES = ("auto", "odometry", "attitude")


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def _unit_q(q) -> tuple[float, float, float, float]:
    try:
        return qnormalize(q)
    except ValueError:
        return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))  # NaN or zero: left for the caller to flag


class StateAssembler:
    """Turns state messages into :class:`State` objects; returns a State when a message completes one.

    Counters: ``unsupported_frames`` (ODOMETRY in frames we cannot use), ``nonfinite`` (states with NaN/inf,
    still returned so that the runner's NaN failsafe sees them), ``incomplete`` (ATTITUDE_QUATERNION before any
    LOCAL_POSITION_NED).
    """

    def __init__(self, source: str = "auto"):
        if source not in SOURCES:
            raise ValueError(f"state source must be one of {SOURCES}, not {source!r}")
        self.source = source
        self.driver: str | None = None if source == "auto" else source
        self.unsupported_frames = 0
        self.nonfinite = 0
        self.incomplete = 0
        self._lpn: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None

    def feed(self, msg) -> State | None:
        """Take any message; return the completed State or None."""
        mid = msg.get_msgId()  # not msg.id: some messages (HIGHRES_IMU) have a field named "id"
        if mid == MSG_ODOMETRY:
            if self.driver == "attitude":
                return None
            state = self.from_odometry(msg)
            if state is not None and self.driver is None:
                self.driver = "odometry"
            return state
        if mid == MSG_ATTITUDE_QUATERNION:
            if self.driver == "odometry":
                return None
            return self.from_attitude(msg)
        if mid == MSG_LOCAL_POSITION_NED:
            self._lpn = ((msg.x, msg.y, msg.z), (msg.vx, msg.vy, msg.vz))
        return None

    def from_odometry(self, msg) -> State | None:
        if msg.frame_id not in POSE_FRAMES_NED:
            self.unsupported_frames += 1
            return None
        q = _unit_q(msg.q)
        v = (msg.vx, msg.vy, msg.vz)
        omega = (msg.rollspeed, msg.pitchspeed, msg.yawspeed)
        child = msg.child_frame_id
        if child in VELOCITY_FRAMES_BODY_FRD:
            v_b = v
        elif child in VELOCITY_FRAMES_EARTH:
            v_b = to_body(q, v)
        elif child == VELOCITY_FRAME_BODY_FLU:
            v_b = (v[0], -v[1], -v[2])
            omega = (omega[0], -omega[1], -omega[2])
        else:
            self.unsupported_frames += 1
            return None
        return self._make((msg.x, msg.y, msg.z), v_b, q, omega, msg.time_usec * 1e-6)

    def from_attitude(self, msg) -> State | None:
        if self._lpn is None:
            self.incomplete += 1
            return None
        p_i, v_i = self._lpn
        q = _unit_q((msg.q1, msg.q2, msg.q3, msg.q4))
        omega = (msg.rollspeed, msg.pitchspeed, msg.yawspeed)
        return self._make(p_i, to_body(q, v_i), q, omega, msg.time_boot_ms * 1e-3)

    def _make(self, p_i, v_b, q, omega_b, time_s: float) -> State:
        p_i = (float(p_i[0]), float(p_i[1]), float(p_i[2]))
        v_b = (float(v_b[0]), float(v_b[1]), float(v_b[2]))
        omega_b = (float(omega_b[0]), float(omega_b[1]), float(omega_b[2]))
        total = sum(p_i) + sum(v_b) + sum(q) + sum(omega_b)  # NaN or inf in any: not finite (one check)
        if not math.isfinite(total) and not _finite(*p_i, *v_b, *q, *omega_b):
            self.nonfinite += 1
        return State(p_i, v_b, q, omega_b, time_s)
