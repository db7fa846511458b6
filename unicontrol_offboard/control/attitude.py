"""Attitude controller, Sect. 3.3: Eq. (12)–(14)."""

from __future__ import annotations

import math

from ..frames import Mat3, Quat, Vec3, mat_t_vec, matvec, qconj, qmul


def attitude_error(q: Quat, q_ref_aug: Quat) -> Vec3:
    """Eq. (12)–(13): Δq = q* ⊙ q̄^ref, flipped to −Δq when Δq0 < 0 so the error stays below 180°,
    then e_b = 2 cos⁻¹(Δq0) Δq_{1:3}/‖Δq_{1:3}‖ (0 when ‖Δq_{1:3}‖ = 0).

    Computed without loss of precision near zero error: 2 cos⁻¹(Δq0) is evaluated as
    2 atan2(‖Δq_{1:3}‖, Δq0) (acos is ill-conditioned near 1), and the ratio angle/‖Δq_{1:3}‖ uses its
    series 2/Δq0 · (1 − n²/(3Δq0²)) for tiny n, so e_b → 2Δq_{1:3} smoothly as the error → 0.
    """
    d = qmul(qconj(q), q_ref_aug)
    d0, d1, d2, d3 = d
    if d0 < 0.0:
        d0, d1, d2, d3 = -d0, -d1, -d2, -d3
    n2 = d1 * d1 + d2 * d2 + d3 * d3
    if n2 < 1e-16:
        if d0 <= 0.0:  # not reachable for a unit quaternion with n≈0, guard anyway
            return (0.0, 0.0, 0.0)
        s = 2.0 / d0 * (1.0 - n2 / (3.0 * d0 * d0))
    else:
        n = math.sqrt(n2)
        s = 2.0 * math.atan2(n, d0) / n
    return (s * d1, s * d2, s * d3)


def _omega_ref_body(c_bi: Mat3, c_ri: Mat3, omega_ref_r: Vec3) -> Vec3:
    """C_bi C_ri^T ω_r^ref: the reference rate resolved in the body frame (Eq. 14)."""
    if omega_ref_r[0] or omega_ref_r[1] or omega_ref_r[2]:
        return matvec(c_bi, mat_t_vec(c_ri, omega_ref_r))
    return omega_ref_r


def control_moment(inertia: Mat3, k_ap: Mat3, k_ad: Mat3, mu: float, e_b: Vec3, c_bi: Mat3, c_ri: Mat3,
                   omega_b: Vec3, omega_ref_r: Vec3) -> Vec3:
    """Eq. (14): m_c = I (K_ap e_b + K_ad (C_bi C_ri^T ω_r^ref − ω_b)) + μ (ω_b × I ω_b)."""
    w_ref_b = _omega_ref_body(c_bi, c_ri, omega_ref_r)
    dw = (w_ref_b[0] - omega_b[0], w_ref_b[1] - omega_b[1], w_ref_b[2] - omega_b[2])
    p = matvec(k_ap, e_b)
    d = matvec(k_ad, dw)
    m = matvec(inertia, (p[0] + d[0], p[1] + d[1], p[2] + d[2]))
    if mu:
        iw = matvec(inertia, omega_b)
        wx, wy, wz = omega_b
        m = (m[0] + mu * (wy * iw[2] - wz * iw[1]),
             m[1] + mu * (wz * iw[0] - wx * iw[2]),
             m[2] + mu * (wx * iw[1] - wy * iw[0]))
    return m


def control_moment_diagonal(i_diag: Vec3, kp: Vec3, kd: Vec3, mu: float, e_b: Vec3, c_bi: Mat3, c_ri: Mat3,
                            omega_b: Vec3, omega_ref_r: Vec3) -> Vec3:
    """Eq. (14) for diagonal I, K_ap and K_ad (all of our airframes): the same law, elementwise."""
    w_ref_b = _omega_ref_body(c_bi, c_ri, omega_ref_r)
    wx, wy, wz = omega_b
    ix, iy, iz = i_diag
    mx = ix * (kp[0] * e_b[0] + kd[0] * (w_ref_b[0] - wx))
    my = iy * (kp[1] * e_b[1] + kd[1] * (w_ref_b[1] - wy))
    mz = iz * (kp[2] * e_b[2] + kd[2] * (w_ref_b[2] - wz))
    if mu:
        # ω × I ω with I diagonal
        mx += mu * (wy * iz * wz - wz * iy * wy)
        my += mu * (wz * ix * wx - wx * iz * wz)
        mz += mu * (wx * iy * wy - wy * ix * wx)
    return (mx, my, mz)
