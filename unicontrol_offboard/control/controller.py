"""The unified controller (Sect. 3, Fig. 2): position → augmented reference, force, attitude.

Platform independent: an airframe enters only through its mass, inertia, force axis f̂_b, f_c,max and
aerodynamic force model. Gains can be changed between any two steps (``set_gains``), e.g. for the
rolling flip case 2 of Sect. 5.3.2.
"""

from __future__ import annotations

import math

from ..airframe import Airframe, Gains
from ..frames import Vec3, dcm_bi
from .aero import make_aero_model
from .attitude import attitude_error, control_moment, control_moment_diagonal
from .force import ForceController
from .position import PositionIntegral, augment_reference, theta_triad
from .types import ControlOutput, NonFiniteInputError, Reference, State, require_finite


class UnifiedController:
    def __init__(self, airframe: Airframe, gains: Gains | None = None, force_axis_b: Vec3 | None = None):
        self.airframe = airframe
        self._gains = gains if gains is not None else airframe.gains
        self.force_axis_b = tuple(force_axis_b) if force_axis_b is not None else airframe.force_axis_b
        self.mass_kg = airframe.mass_kg
        self.inertia = airframe.inertia_kg_m2
        self.force = ForceController(airframe.mass_kg, airframe.fc_max_n, make_aero_model(airframe.aero))
        self.position_integral = PositionIntegral()
        self._diag = None
        self.gains = self._gains  # runs the setter: precomputes the diagonal fast path

    @property
    def gains(self) -> Gains:
        return self._gains

    @gains.setter
    def gains(self, g: Gains) -> None:
        """Any gain may change between two steps; the diagonal fast path of Eq. (14) is re-derived."""
        self._gains = g
        self._theta_max_rad = math.radians(g.theta_max_deg)
        mats = (self.inertia, g.K_ap, g.K_ad)
        if all(m[i][j] == 0.0 for m in mats for i in range(3) for j in range(3) if i != j):
            self._diag = tuple((m[0][0], m[1][1], m[2][2]) for m in mats)
        else:
            self._diag = None

    def set_gains(self, **values) -> None:
        """Change gains between steps: K_pp, K_pd, K_ap, K_ad (scalar, 3-vector or 3×3), K_v, K_hp, K_hi, mu,
        K_pi (the optional position integral, control/position.py)."""
        self.gains = self.gains.with_values(**values)

    def reset(self) -> None:
        self.force.reset()
        self.position_integral.reset()

    def update(self, state: State, ref: Reference, dt: float) -> ControlOutput:
        """One control step. Raises :class:`NonFiniteInputError` for NaN/inf inputs or a bad dt."""
        if not (math.isfinite(dt) and dt > 0.0):
            raise NonFiniteInputError(f"dt must be finite and positive, got {dt!r}")
        if not math.isfinite(sum(state.p_i) + sum(state.v_b) + sum(state.q) + sum(state.omega_b)
                             + sum(ref.p_i) + sum(ref.q) + sum(ref.v_r) + sum(ref.omega_r)):
            for name, vals in (("state.p_i", state.p_i), ("state.v_b", state.v_b), ("state.q", state.q),
                               ("state.omega_b", state.omega_b), ("reference.p_i", ref.p_i),
                               ("reference.q", ref.q), ("reference.v_r", ref.v_r),
                               ("reference.omega_r", ref.omega_r)):
                require_finite(name, vals)
            raise NonFiniteInputError("state/reference values overflow")
        q, q_ref = state.q, ref.q
        if abs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) > 1e-12:
            q = _unit(q, "state.q")
        if abs(q_ref[0] * q_ref[0] + q_ref[1] * q_ref[1] + q_ref[2] * q_ref[2] + q_ref[3] * q_ref[3] - 1.0) > 1e-12:
            q_ref = _unit(q_ref, "reference.q")
        g = self._gains
        f_hat = self.force_axis_b

        c_bi, c_ri = dcm_bi(q), dcm_bi(q_ref)
        if ref.position_control and (g.K_pp or g.K_pd or g.K_pi):
            lim = self._theta_max_rad
            if g.K_pi:
                theta = theta_triad(f_hat, c_bi, c_ri, state.v_b, state.p_i, ref.p_i, ref.v_r, g.K_pp, g.K_pd,
                                    lim, self.position_integral.term(g.K_pi))
                if max(abs(theta[0]), abs(theta[1]), abs(theta[2])) < lim:  # conditional integration
                    self.position_integral.update(ref.p_i, state.p_i, dt, g.position_integral_limit_m_s)
            else:
                theta = theta_triad(f_hat, c_bi, c_ri, state.v_b, state.p_i, ref.p_i, ref.v_r, g.K_pp, g.K_pd, lim)
            q_aug = augment_reference(q_ref, theta)
        else:
            theta, q_aug = (0.0, 0.0, 0.0), q_ref

        fc, fc_raw, a_des = self.force.update(c_bi, state.v_b, state.p_i[2], c_ri, ref.v_r, ref.p_i[2], f_hat,
                                              g.K_v, g.K_hp, g.K_hi, g.height_integral_limit_m_s, dt)
        e_b = attitude_error(q, q_aug)
        if self._diag is not None:
            i_d, kp_d, kd_d = self._diag
            m_c = control_moment_diagonal(i_d, kp_d, kd_d, g.mu, e_b, c_bi, c_ri, state.omega_b, ref.omega_r)
        else:
            m_c = control_moment(self.inertia, g.K_ap, g.K_ad, g.mu, e_b, c_bi, c_ri, state.omega_b, ref.omega_r)
        return ControlOutput(fc, m_c, q_aug, e_b, theta, a_des, fc_raw)


def _unit(q, name: str):
    n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    if not n2 > 1e-12:
        raise NonFiniteInputError(f"{name} is not a rotation (norm {math.sqrt(n2):.3g})")
    if abs(n2 - 1.0) < 1e-12:
        return q
    n = math.sqrt(n2)
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)
