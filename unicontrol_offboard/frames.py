"""Frames, quaternions and rotations — the one place the convention is written down.

Convention (Bulka & Nahon, Sect. 2 and the list of symbols):

* ``F_i`` inertial frame, north-east-down (NED).
* ``F_b`` body frame, front-right-down (FRD).
* ``F_r`` reference body frame (the body frame the reference attitude would have).
* ``q = [q0, q1, q2, q3]`` is a unit quaternion, scalar first, Hamilton product ``⊙``. It is the
  orientation of the body relative to the inertial frame: a vector resolved in the body frame is
  resolved in the inertial frame by ``v_i = q ⊙ v_b ⊙ q*`` and the kinematics are Eq. (3),
  ``q̇ = ½ q ⊙ ω_b``.
* ``C_bi`` is the direction cosine matrix *from* ``F_i`` *to* ``F_b``: ``v_b = C_bi v_i``. Hence
  ``C_bi = R(q)^T`` where ``R(q)`` is the usual rotation matrix of ``q``.
* Euler angles (roll φ, pitch θ, yaw ψ) are the aerospace Z-Y-X sequence and are used only for
  reporting and for writing references; the controller never uses them.

Everything here works on plain Python floats (tuples): a control step handles a few 3-vectors and
quaternions, and for objects that small the interpreter's float arithmetic is several times faster
than numpy's per-call overhead. Functions accept any indexable sequence (list, tuple, ndarray).

Conversions to other conventions live at the boundaries only (the MAVLink link converts PX4's
``q`` — which is the same Hamilton, scalar-first, body-to-NED quaternion — and JSBSim's Euler
angles in the plant).
"""

from __future__ import annotations

import math
from typing import Sequence

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]

IDENTITY_Q: Quat = (1.0, 0.0, 0.0, 0.0)
GRAVITY_M_S2 = 9.80665  # standard gravity (ISO 80000-3); g_i = [0, 0, +g] in NED


def qmul(a: Sequence[float], b: Sequence[float]) -> Quat:
    """Hamilton product ``a ⊙ b`` (scalar first)."""
    a0, a1, a2, a3 = a[0], a[1], a[2], a[3]
    b0, b1, b2, b3 = b[0], b[1], b[2], b[3]
    return (
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    )


def qconj(q: Sequence[float]) -> Quat:
    """Conjugate ``q*`` (the inverse of a unit quaternion)."""
    return (q[0], -q[1], -q[2], -q[3])


def qnormalize(q: Sequence[float]) -> Quat:
    """Unit quaternion in the direction of ``q``. Raises ``ValueError`` for a zero quaternion."""
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if not n > 1e-12:
        raise ValueError(f"cannot normalise quaternion {tuple(q)!r}")
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def qaxis(axis: int, angle_rad: float) -> Quat:
    """Elementary rotation about body axis 0 (x), 1 (y) or 2 (z) — Eq. (7a–7c)."""
    h = 0.5 * angle_rad
    c, s = math.cos(h), math.sin(h)
    if axis == 0:
        return (c, s, 0.0, 0.0)
    if axis == 1:
        return (c, 0.0, s, 0.0)
    if axis == 2:
        return (c, 0.0, 0.0, s)
    raise ValueError(f"axis must be 0, 1 or 2, not {axis!r}")


def q_from_axis_angle(axis: Sequence[float], angle_rad: float) -> Quat:
    """Quaternion of a rotation by ``angle_rad`` about the unit vector ``axis``."""
    n = math.sqrt(axis[0] ** 2 + axis[1] ** 2 + axis[2] ** 2)
    if not n > 0.0:
        return IDENTITY_Q
    s = math.sin(0.5 * angle_rad) / n
    return (math.cos(0.5 * angle_rad), axis[0] * s, axis[1] * s, axis[2] * s)


def dcm_bi(q: Sequence[float]) -> Mat3:
    """``C_bi``: the DCM from ``F_i`` to ``F_b`` of the body attitude ``q`` (``v_b = C_bi v_i``)."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    return (
        (1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)),
        (2 * (q1 * q2 - q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 + q0 * q1)),
        (2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)),
    )


def to_body(q: Sequence[float], v_i: Sequence[float]) -> Vec3:
    """``C_bi v_i``: resolve an inertial (NED) vector in the body frame of attitude ``q``."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    x, y, z = v_i[0], v_i[1], v_i[2]
    return (
        (1 - 2 * (q2 * q2 + q3 * q3)) * x + 2 * (q1 * q2 + q0 * q3) * y + 2 * (q1 * q3 - q0 * q2) * z,
        2 * (q1 * q2 - q0 * q3) * x + (1 - 2 * (q1 * q1 + q3 * q3)) * y + 2 * (q2 * q3 + q0 * q1) * z,
        2 * (q1 * q3 + q0 * q2) * x + 2 * (q2 * q3 - q0 * q1) * y + (1 - 2 * (q1 * q1 + q2 * q2)) * z,
    )


def to_inertial(q: Sequence[float], v_b: Sequence[float]) -> Vec3:
    """``C_bi^T v_b``: resolve a body vector in the inertial (NED) frame."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    x, y, z = v_b[0], v_b[1], v_b[2]
    return (
        (1 - 2 * (q2 * q2 + q3 * q3)) * x + 2 * (q1 * q2 - q0 * q3) * y + 2 * (q1 * q3 + q0 * q2) * z,
        2 * (q1 * q2 + q0 * q3) * x + (1 - 2 * (q1 * q1 + q3 * q3)) * y + 2 * (q2 * q3 - q0 * q1) * z,
        2 * (q1 * q3 - q0 * q2) * x + 2 * (q2 * q3 + q0 * q1) * y + (1 - 2 * (q1 * q1 + q2 * q2)) * z,
    )


def q_from_euler(roll_rad: float, pitch_rad: float, yaw_rad: float) -> Quat:
    """Attitude from Z-Y-X Euler angles: ``q = q_z(ψ) ⊙ q_y(θ) ⊙ q_x(φ)``."""
    cr, sr = math.cos(0.5 * roll_rad), math.sin(0.5 * roll_rad)
    cp, sp = math.cos(0.5 * pitch_rad), math.sin(0.5 * pitch_rad)
    cy, sy = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    return (
        cy * cp * cr + sy * sp * sr,
        cy * cp * sr - sy * sp * cr,
        cy * sp * cr + sy * cp * sr,
        sy * cp * cr - cy * sp * sr,
    )


def euler_from_q(q: Sequence[float]) -> Vec3:
    """Z-Y-X Euler angles ``(roll, pitch, yaw)`` in rad, for reporting. Pitch is clamped to ±90°."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    roll = math.atan2(2.0 * (q0 * q1 + q2 * q3), 1.0 - 2.0 * (q1 * q1 + q2 * q2))
    s = 2.0 * (q0 * q2 - q3 * q1)
    pitch = math.asin(max(-1.0, min(1.0, s)))
    yaw = math.atan2(2.0 * (q0 * q3 + q1 * q2), 1.0 - 2.0 * (q2 * q2 + q3 * q3))
    return (roll, pitch, yaw)


def wrap_pi(angle_rad: float) -> float:
    """Wrap an angle to [-π, π)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def rotation_angle(q: Sequence[float]) -> float:
    """Angle in [0, π] of the rotation ``q`` (sign-invariant), accurate near zero."""
    n = math.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return 2.0 * math.atan2(n, abs(q[0]))


def cross(a: Sequence[float], b: Sequence[float]) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def matvec(m: Sequence[Sequence[float]], v: Sequence[float]) -> Vec3:
    r0, r1, r2 = m[0], m[1], m[2]
    x, y, z = v[0], v[1], v[2]
    return (
        r0[0] * x + r0[1] * y + r0[2] * z,
        r1[0] * x + r1[1] * y + r1[2] * z,
        r2[0] * x + r2[1] * y + r2[2] * z,
    )


def mat_t_vec(m: Sequence[Sequence[float]], v: Sequence[float]) -> Vec3:
    """``mᵀ v`` (e.g. ``C_bi^T v_b``: body to inertial with a precomputed DCM)."""
    r0, r1, r2 = m[0], m[1], m[2]
    x, y, z = v[0], v[1], v[2]
    return (
        r0[0] * x + r1[0] * y + r2[0] * z,
        r0[1] * x + r1[1] * y + r2[1] * z,
        r0[2] * x + r1[2] * y + r2[2] * z,
    )


def norm(v: Sequence[float]) -> float:
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
