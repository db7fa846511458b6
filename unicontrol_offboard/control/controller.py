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
from .attitude import attitude_error, control_moment
from .force import ForceController
from .position import augment_reference, theta_triad
from .types import ControlOutput, NonFiniteInputError, Reference, State, require_finite


class UnifiedController:
    def __init__(self, airframe: Airframe, gains: Gains | None = None, force_axis_b: Vec3 | None = None):
        self.airframe = airframe
        self.gains = gains if gains is not None else airframe.gains
        self.force_axis_b = tuple(force_axis_b) if force_axis_b is not None else airframe.force_axis_b
        self.mass_kg = airframe.mass_kg
        self.inertia = airframe.inertia_kg_m2
        self.force = ForceController(airframe.mass_kg, airframe.fc_max_n, make_aero_model(airframe.aero))

    def set_gains(self, **values) -> None:
        """Change gains between steps: K_pp, K_pd, K_ap, K_ad (scalar, 3-vector or 3×3), K_v, K_hp, K_hi, mu."""
        self.gains = self.gains.with_values(**values)

    def reset(self) -> None:
        self.force.reset()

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
        q = _unit(state.q, "state.q")
        q_ref = _unit(ref.q, "reference.q")
        g = self.gains
        f_hat = self.force_axis_b

        c_bi, c_ri = dcm_bi(q), dcm_bi(q_ref)
        if ref.position_control and (g.K_pp or g.K_pd):
            theta = theta_triad(f_hat, c_bi, c_ri, state.v_b, state.p_i, ref.p_i, ref.v_r, g.K_pp, g.K_pd,
                                math.radians(g.theta_max_deg))
            q_aug = augment_reference(q_ref, theta)
        else:
            theta, q_aug = (0.0, 0.0, 0.0), q_ref

        fc, fc_raw, a_des = self.force.update(c_bi, state.v_b, state.p_i[2], c_ri, ref.v_r, ref.p_i[2], f_hat,
                                              g.K_v, g.K_hp, g.K_hi, g.height_integral_limit_m_s, dt)
        e_b = attitude_error(q, q_aug)
        m_c = control_moment(self.inertia, g.K_ap, g.K_ad, g.mu, e_b, c_bi, c_ri, state.omega_b, ref.omega_r)
        return ControlOutput(f_c=fc, m_c=m_c, q_ref_aug=q_aug, e_b=e_b, theta=theta, a_des_b=a_des,
                             f_c_unclamped=fc_raw)


def _unit(q, name: str):
    n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    if not n2 > 1e-12:
        raise NonFiniteInputError(f"{name} is not a rotation (norm {math.sqrt(n2):.3g})")
    if abs(n2 - 1.0) < 1e-12:
        return q
    n = math.sqrt(n2)
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)
