"""Position controller, Sect. 3.1: Eq. (6)–(8)."""

from __future__ import annotations

import math

from ..frames import Mat3, Quat, Vec3, mat_t_vec, matvec, qmul


def theta_triad(f_hat_b: Vec3, c_bi: Mat3, c_ri: Mat3, v_b: Vec3, p_i: Vec3, p_ref_i: Vec3, v_ref_r: Vec3,
                k_pp: float, k_pd: float, theta_max_rad: float, i_term_i: Vec3 = (0.0, 0.0, 0.0)) -> Vec3:
    """Eq. (6): Θ = f̂_r^ref × (K_pp C_ri (p_i^ref − p_i) + K_pd (v_r^ref − C_ri C_bi^T v_b)),
    each component then limited to ±θ_max (45°, Sect. 3.1).

    ``c_bi``/``c_ri`` are the DCMs from F_i to F_b / F_r (``frames.dcm_bi`` of q / q^ref);
    ``f̂_r^ref`` is component-wise equal to ``f̂_b``. ``i_term_i`` (rad, in F_i) is the optional integral
    term K_pi ∫(p_i^ref − p_i) dt of :class:`PositionIntegral`, added to the proportional term; zero is the
    paper's law.
    """
    # C_ri is linear: K_pp C_ri Δp_i − K_pd C_ri v_i = C_ri (K_pp Δp_i − K_pd v_i), one product fewer
    v_i = mat_t_vec(c_bi, v_b)
    e = matvec(c_ri, (k_pp * (p_ref_i[0] - p_i[0]) - k_pd * v_i[0] + i_term_i[0],
                      k_pp * (p_ref_i[1] - p_i[1]) - k_pd * v_i[1] + i_term_i[1],
                      k_pp * (p_ref_i[2] - p_i[2]) - k_pd * v_i[2] + i_term_i[2]))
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


class PositionIntegral:
    """Optional integral of the position error (an extension of Eq. 6, off unless K_pi > 0).

    The paper's position law is PD: a steady force the reference does not know of — wind, rotor drag in
    wind, a trim error — leaves a steady position error e = Θ_needed / K_pp (a quadrotor in a 2 m/s breeze:
    ~0.8 m at K_pp 0.12). With K_pi the term K_pi ∫(p_i^ref − p_i) dt joins K_pp Δp inside Eq. (6) and takes
    that offset away. The integral is kept in F_i (wind is inertial; it survives the reference frame turning
    or rolling, like the height integral of control/force.py) and protected against wind-up: each component
    is clamped to ±limit (m·s), and it is frozen while the position controller is off (a flip) or any Θ
    component sits at its ±θ_max limit (conditional integration). Sect. 3.4's stability conditions cover
    the PD law only; keep K_pi small against K_pp (integral time K_pp/K_pi of several seconds).
    """

    __slots__ = ("integral_m_s",)

    def __init__(self) -> None:
        self.integral_m_s = [0.0, 0.0, 0.0]

    def reset(self) -> None:
        self.integral_m_s = [0.0, 0.0, 0.0]

    def term(self, k_pi: float) -> Vec3:
        i = self.integral_m_s
        return (k_pi * i[0], k_pi * i[1], k_pi * i[2])

    def update(self, p_ref_i: Vec3, p_i: Vec3, dt: float, limit_m_s: float) -> None:
        i = self.integral_m_s
        for k in range(3):
            i[k] = min(limit_m_s, max(-limit_m_s, i[k] + (p_ref_i[k] - p_i[k]) * dt))
