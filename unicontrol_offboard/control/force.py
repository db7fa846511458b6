"""Force controller, Sect. 3.2: Eq. (9)–(11)."""

from __future__ import annotations

from ..frames import GRAVITY_M_S2, Mat3, Vec3, mat_t_vec, matvec
from .aero import AeroFn


class ForceController:
    """f^c = (−m C_bi g_i − f_b^aero + m a_b^des)ᵀ f̂_b, limited to [0, f_c,max] (Eq. 11), with
    a_b^des = K_v (C_bi C_ri^T v_r^ref − v_b) + K_hp Δh_b + K_hi ∫Δh_b dt (Eq. 9) and
    Δh_b = C_bi [0, 0, p_z^ref − p_z]^T (Eq. 10).

    The height integral is kept as the scalar ∫(p_z^ref − p_z) dt in F_i and resolved in F_b each step
    (C_bi [0, 0, I]^T). This equals the paper's ∫Δh_b dt while the attitude changes slowly, and does not
    wind the integral up through a flip. Anti-windup: (1) the integral is clamped to
    ±height_integral_limit (m·s); (2) conditional integration — it is frozen while f^c is saturated
    (at 0 or f_c,max) and integrating would drive it further into that limit.
    """

    def __init__(self, mass_kg: float, fc_max_n: float, aero: AeroFn):
        self.mass_kg = mass_kg
        self.fc_max_n = fc_max_n
        self.aero = aero
        self.height_integral_m_s = 0.0

    def reset(self) -> None:
        self.height_integral_m_s = 0.0

    def update(self, c_bi: Mat3, v_b: Vec3, p_z: float, c_ri: Mat3, v_ref_r: Vec3, p_ref_z: float,
               f_hat_b: Vec3, k_v: float, k_hp: float, k_hi: float, integral_limit: float,
               dt: float) -> tuple[float, float, Vec3]:
        """Return (f^c clamped, f^c unclamped, a_b^des)."""
        dh = p_ref_z - p_z
        hz_b = (c_bi[0][2], c_bi[1][2], c_bi[2][2])  # C_bi [0, 0, 1]^T
        if v_ref_r[0] or v_ref_r[1] or v_ref_r[2]:
            v_ref_b = matvec(c_bi, mat_t_vec(c_ri, v_ref_r))
        else:
            v_ref_b = v_ref_r
        m = self.mass_kg
        fa = self.aero(v_b)
        h_old = k_hp * dh + k_hi * self.height_integral_m_s
        # f^c with the previous integral (C_bi g_i = g·hz_b)
        mg = m * GRAVITY_M_S2
        fc = ((-mg * hz_b[0] - fa[0] + m * (k_v * (v_ref_b[0] - v_b[0]) + hz_b[0] * h_old)) * f_hat_b[0]
              + (-mg * hz_b[1] - fa[1] + m * (k_v * (v_ref_b[1] - v_b[1]) + hz_b[1] * h_old)) * f_hat_b[1]
              + (-mg * hz_b[2] - fa[2] + m * (k_v * (v_ref_b[2] - v_b[2]) + hz_b[2] * h_old)) * f_hat_b[2])
        # conditional integration: integrating changes f^c by m K_hi ΔI (hz_b · f̂_b); skip it when f^c is
        # already at a limit and the change would push it further in
        gain = m * k_hi * (hz_b[0] * f_hat_b[0] + hz_b[1] * f_hat_b[1] + hz_b[2] * f_hat_b[2])
        integ = min(integral_limit, max(-integral_limit, self.height_integral_m_s + dh * dt))
        d_fc = gain * (integ - self.height_integral_m_s)
        if not ((fc >= self.fc_max_n and d_fc > 0.0) or (fc <= 0.0 and d_fc < 0.0)):
            self.height_integral_m_s = integ
            fc += d_fc
        h = k_hp * dh + k_hi * self.height_integral_m_s
        a_des = (
            k_v * (v_ref_b[0] - v_b[0]) + hz_b[0] * h,
            k_v * (v_ref_b[1] - v_b[1]) + hz_b[1] * h,
            k_v * (v_ref_b[2] - v_b[2]) + hz_b[2] * h,
        )
        if fc >= self.fc_max_n:
            return self.fc_max_n, fc, a_des
        if fc <= 0.0:
            return 0.0, fc, a_des
        return fc, fc, a_des
