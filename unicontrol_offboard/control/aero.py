"""Aerodynamic force models f_b^aero(v_b) for the force controller, Eq. (11).

Sect. 3.2: "a curve fit of this force as a function of velocity can be approximated from a simulation
environment for winged vehicles, and can be approximated as zero or a pure drag force for wingless
vehicles". Three models, chosen per airframe in its TOML ``[aero]`` table:

* ``none``: f = 0.
* ``drag``: f = -½ ρ C_D A |v| v (isotropic body drag).
* ``lift_drag``: quasi-steady all-angle wing model in the body x–z plane plus side drag.
  α = atan2(w, u); attached-flow lift C_L = K_p sin α cos α blended, by a sigmoid centred at the stall
  angle (measured from the nearest of 0° and 180°), into the flat plate C_L = C_D90 sin α cos α;
  C_D = C_D0 + (C_D90 − C_D0) sin² α; lift ⊥ to the x–z velocity, drag opposite to it; side force
  −½ ρ (C_D A)_side |v| v_y. Coefficients are the McFoamy figures cited in the airframe file.

Velocities are relative to the air; the controller does not know the wind, so it uses v_b.
"""

from __future__ import annotations

import math
from typing import Callable

from ..airframe import RHO_SEA_LEVEL_KG_M3, AeroModel
from ..frames import Vec3

AeroFn = Callable[[Vec3], Vec3]
_BLEND_WIDTH_RAD = math.radians(4.0)


def _zero(v_b: Vec3) -> Vec3:
    return (0.0, 0.0, 0.0)


def make_aero_model(model: AeroModel, rho: float = RHO_SEA_LEVEL_KG_M3) -> AeroFn:
    """Return ``f(v_b) -> f_b^aero`` (N, FRD) for the airframe's model."""
    if model.kind == "none":
        return _zero
    if model.kind == "drag":
        k = 0.5 * rho * model.params["cd_area_m2"]

        def drag(v_b: Vec3) -> Vec3:
            s = -k * math.sqrt(v_b[0] * v_b[0] + v_b[1] * v_b[1] + v_b[2] * v_b[2])
            return (s * v_b[0], s * v_b[1], s * v_b[2])

        return drag
    if model.kind == "lift_drag":
        p = model.params
        half_rho_s = 0.5 * rho * p["wing_area_m2"]
        kp, cd0, cd90 = p["lift_slope_per_rad"], p["cd0"], p["cd90"]
        a_stall = p["stall_angle_rad"]
        k_side = 0.5 * rho * p["side_cd_area_m2"]

        def lift_drag(v_b: Vec3) -> Vec3:
            u, v, w = v_b[0], v_b[1], v_b[2]
            fy = -k_side * math.sqrt(u * u + v * v + w * w) * v
            v2 = u * u + w * w
            if v2 < 1e-8:
                return (0.0, fy, 0.0)
            vxz = math.sqrt(v2)
            sa, ca = w / vxz, u / vxz
            a_eff = math.atan2(abs(sa), abs(ca))  # angle from the nearest of 0° / 180°
            x = (a_eff - a_stall) / _BLEND_WIDTH_RAD
            sigma = 1.0 / (1.0 + math.exp(-x)) if x > -40.0 else 0.0
            cl = ((1.0 - sigma) * kp + sigma * cd90) * sa * ca
            cd = cd0 + (cd90 - cd0) * sa * sa
            q_s = half_rho_s * v2
            # drag along -(cos α, sin α); lift along (sin α, -cos α) in the body x–z plane
            return (q_s * (cl * sa - cd * ca), fy, q_s * (-cl * ca - cd * sa))

        return lift_drag
    raise ValueError(f"unknown aero model {model.kind!r}")
