"""The plant's own rotation helpers (it never imports ``unicontrol_offboard``: it is the real world, not the
controller's model of it). Quaternions are Hamilton, scalar first, ``q_nb`` rotating body FRD to NED, as PX4's
and as the MAVLink HIL messages carry them."""

from __future__ import annotations

import math


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def quat_from_rotvec(v):
    ang = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if ang < 1e-12:
        return (1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2])
    s = math.sin(0.5 * ang) / ang
    return (math.cos(0.5 * ang), v[0] * s, v[1] * s, v[2] * s)


def rotate_inverse(q, v):
    """Rotate a NED vector into the body frame (q rotates body to NED)."""
    w, x, y, z = q
    return _rotate((w, -x, -y, -z), v)


def rotate(q, v):
    return _rotate(q, v)


def _rotate(q, v):
    w, x, y, z = q
    vx, vy, vz = v
    # t = 2 q_vec × v ; v' = v + w t + q_vec × t
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx))


def euler_from_q(q):
    """ZYX (yaw, pitch, roll) Euler angles of q_nb, as PX4's ATTITUDE message: (roll, pitch, yaw)."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def euler_to_q(phi: float, th: float, psi: float) -> tuple[float, float, float, float]:
    """Z-Y-X Euler angles -> q_nb (Hamilton, scalar first, body -> NED)."""
    cf, sf = math.cos(0.5 * phi), math.sin(0.5 * phi)
    ct, st = math.cos(0.5 * th), math.sin(0.5 * th)
    cp, sp = math.cos(0.5 * psi), math.sin(0.5 * psi)
    return (cf * ct * cp + sf * st * sp, sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp, cf * ct * sp - sf * st * cp)
