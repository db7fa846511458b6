"""Agile fixed-wing allocation (McFoamy), Sect. 4.2.2, Eq. (67)–(69).

Outputs: throttle (x = u², RPM²), aileron, elevator, rudder (degrees). Table 1: ``f̂_b = [1, 0, 0]``,
``k_t(J)`` a polynomial in the advance ratio, propeller torque neglected (k_q = 0) and
``r_1 × f̂_b = 0``, so the force row is ``k_t(J) u_1²`` (Eq. 68) and the moments come from the three
surfaces washed by the one slipstream ``v_s`` (Eq. 67).

**Thrust raised for control authority** (Sect. 4.2.2: "in the case of a saturated control surface, the
thruster can also be used to generate more slipstream"; seen in Sect. 5.3.3–5.3.4): the deflections
needed for ``m^c`` scale with ``1/v_s²``. The slipstream at which every deflection just fits within its
limit is ``v_req² = max_i |δ_i(v_s = 1)| / δ_max,i`` — independent of the current slipstream. At the
steady slipstream of ``f^c``, ``max(v_floor, v_s(f^c))`` (Eq. 61 with its hover floor, Sect. 4.1.2), a
surface saturates exactly when ``v_req`` exceeds it. Only then is the thruster commanded
``max(f^c, T_req)`` with ``T_req = ρπR²(v_req² − v_bl²)/2`` (Eq. 61 solved for the thrust), limited to
the propeller's range; otherwise the thrust is ``f^c``. A thrust below the floor's would add no
slipstream the allocation counts, so the raise starts at the floor's thrust: the thrust steps from
``f^c`` to ``ρπR²(v_floor² − v_bl²)/2`` when ``v_req`` crosses ``v_floor`` with ``f^c`` below that
(in hover ``f^c ≈ m g`` is at the floor already). The rule depends on the command and ``v_bl`` only,
not on the filter state, so it cannot chatter with the slipstream. While the filtered slipstream catches
up (or when full thrust is not enough) the surfaces saturate and the moment is desaturated as for every
square airframe (thrust, roll+pitch, yaw). The achieved force then exceeds the commanded one — both are
reported.
"""

from __future__ import annotations

from ..airframe import RHO_SEA_LEVEL_KG_M3, Airframe, Propeller
from .base import OperatingPoint
from .geometry import Geometry, Matrix, columns_to_matrix, make_geometry, require_structure, rotor_column, \
    surface_column
from .square import SquareAllocator


def effectiveness(geom: Geometry, prop: Propeller, op: OperatingPoint) -> Matrix:
    """Eq. (67)–(68): throttle ``[k_t(J), r₁ × k_t f̂ ± k_q f̂]`` (= ``[k_t(J), 0]`` for Table 1), surface
    j ``[0, c_j v_s² Σ r × d̂]`` (both aileron halves in one column)."""
    cols: list = [None] * geom.n
    j = op.j[0]
    cols[geom.rotor_cols[0]] = rotor_column(prop.k_t(j), prop.k_q(j), geom.rotor_spin[0],
                                            geom.rotor_r_cross_f[0], geom.f_hat)
    for k, out in enumerate(geom.surface_cols):
        v = op.v_s[k]
        cols[out] = surface_column(geom.surface_c[k] * v * v, geom.surface_arm[k])
    return columns_to_matrix(cols)


class AgileFixedWingAllocator(SquareAllocator):
    kind = "agile_fixed_wing"
    raise_thrust_for_authority = True

    def __init__(self, airframe: Airframe, axis_priority=None, raise_thrust: bool = True):
        require_structure(airframe, self.kind, 1, 3, False)
        self.geometry = make_geometry(airframe)
        self.raise_thrust_for_authority = raise_thrust
        super().__init__(airframe, axis_priority)
        if self._binv1 is None:
            raise ValueError(f"{airframe.source_path}: Eq. (69) needs k_q(J) proportional to k_t(J) (Table 1: k_q = 0)")
        p = airframe.propeller
        self._half_rho_area = 0.5 * RHO_SEA_LEVEL_KG_M3 * p.disk_area_m2
        self._throttle = self.rotor_outputs[0]
        floor = self.hover_operating_point().v_s[0]  # Sect. 4.1.2 bound, the same for all three surfaces
        self._floor2 = floor * floor

    def effectiveness(self, op: OperatingPoint) -> Matrix:
        return effectiveness(self.geometry, self.airframe.propeller, op)

    def required_thrust(self, m) -> float:
        """``T_req`` of the module docstring (N): the least thrust whose steady slipstream makes every
        deflection for moment ``m`` fit its limit (uses the current longitudinal speed v_bl); 0 when they
        fit at the hover-floor slipstream already (no thrust is needed for them)."""
        m0, m1, m2 = m
        v2_req = 0.0
        for i in self.surface_outputs:
            r = self._binv1[i]  # row of B⁻¹ at v_s = 1 m/s: δ_i v_s²
            need = abs(r[1] * m0 + r[2] * m1 + r[3] * m2) / self.hi[i]
            if need > v2_req:
                v2_req = need
        if v2_req <= self._floor2:
            return 0.0
        return self._half_rho_area * (v2_req - self._v_bl * self._v_bl)

    def _solve(self, f_c, m, op):
        f = f_c
        if self.raise_thrust_for_authority:
            t_req = self.required_thrust(m)
            if t_req > f:
                f = t_req
        return self.solve_wrench((f, m[0], m[1], m[2]), op)
