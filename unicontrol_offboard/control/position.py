"""Position controller, Sect. 3.1: Eq. (6)–(8)."""

from __future__ import annotations

import math

from ..frames import Mat3, Quat, Vec3, mat_t_vec, matvec, qmul


def theta_triad(f_hat_b: Vec3, c_bi: Mat3, c_ri: Mat3, v_b: Vec3, p_i: Vec3, p_ref_i: Vec3, v_ref_r: Vec3,
                k_pp: float, k_pd: float, theta_max_rad: float) -> Vec3:
    """Eq. (6): Θ = f̂_r^ref × (K_pp C_ri (p_i^ref − p_i) + K_pd (v_r^ref − C_ri C_bi^T v_b)),
    each component then limited to ±θ_max (45°, Sect. 3.1).

    ``c_bi``/``c_ri`` are the DCMs from F_i to F_b / F_r (``frames.dcm_bi`` of q / q^ref);
    ``f̂_r^ref`` is component-wise equal to ``f̂_b``.
    """
    # C_ri is linear: K_pp C_ri Δp_i − K_pd C_ri v_i = C_ri (K_pp Δp_i − K_pd v_i), one product fewer
    v_i = mat_t_vec(c_bi, v_b)
    e = matvec(c_ri, (k_pp * (p_ref_i[0] - p_i[0]) - k_pd * v_i[0],
                      k_pp * (p_ref_i[1] - p_i[1]) - k_pd * v_i[1],
                      k_pp * (p_ref_i[2] - p_i[2]) - k_pd * v_i[2]))
    ex, ey, ez = e[0] + k_pd * v_ref_r[0], e[1] + k_pd * v_ref_r[1], e[2] + k_pd * v_ref_r[2]
    fx, fy, fz = f_hat_b[0], f_hat_b[1], f_hat_b[2]
    tx, ty, tz = fy * ez - fz * ey, fz * ex - fx * ez, fx * ey - fy * ex
    lim = theta_max_rad
    return (min(lim, max(-lim, tx)), min(lim, max(-lim, ty)), min(lim, max(-lim, tz)))


def augment_reference(q_ref: Quat, theta: Vec3) -> Quat:
    """Eq. (7)–(8): q̄^ref = q^ref ⊙ q^z ⊙ q^y ⊙ q^x, with q^x = [cos Θx/2, sin Θx/2, 0, 0] etc.

    The product q^z ⊙ q^y ⊙ q^x of the three elementary rotations is expanded in closed form.
    """
    cz, sz = math.cos(0.5 * theta[2]), math.sin(0.5 * theta[2])
    cy, sy = math.cos(0.5 * theta[1]), math.sin(0.5 * theta[1])
    cx, sx = math.cos(0.5 * theta[0]), math.sin(0.5 * theta[0])
    zyx = (cz * cy * cx + sz * sy * sx,
           cz * cy * sx - sz * sy * cx,
           cz * sy * cx + sz * cy * sx,
           sz * cy * cx - cz * sy * sx)
    return qmul(q_ref, zyx)
