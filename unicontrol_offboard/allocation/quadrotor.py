"""Quadrotor 'X' allocation, Sect. 4.2.1, Eq. (64)–(66).

Four propellers, variables ``x_j = u_j²`` (RPM²). Table 1: ``f̂_b = [0, 0, −1]``, constant ``k_t``
and ``k_q`` (near hover, Sect. 4.1.1), so ``B`` is constant and ``B⁻¹`` (Eq. 66) is computed once.
If an airframe file gives ``k_t(J)``/``k_q(J)`` polynomials instead, ``B`` is rebuilt from the same
function every step. Reaction torque of rotor j: ``spin_j · k_q u_j² f̂_b`` (Eq. 58b sign).
"""

from __future__ import annotations

from ..airframe import Airframe, Propeller
from .base import OperatingPoint
from .geometry import Geometry, Matrix, columns_to_matrix, make_geometry, require_structure, rotor_column
from .square import SquareAllocator


def effectiveness(geom: Geometry, prop: Propeller, op: OperatingPoint) -> Matrix:
    """Eq. (64)–(65): column j = ``[k_t, r_j × k_t f̂_b ± k_q f̂_b]`` (w = B x, x = u²)."""
    cols: list = [None] * geom.n
    for k, out in enumerate(geom.rotor_cols):
        j = op.j[k]
        cols[out] = rotor_column(prop.k_t(j), prop.k_q(j), geom.rotor_spin[k], geom.rotor_r_cross_f[k], geom.f_hat)
    return columns_to_matrix(cols)


class QuadrotorAllocator(SquareAllocator):
    kind = "quadrotor"

    def __init__(self, airframe: Airframe, axis_priority=None, airmode: bool = True):
        """``airmode`` (on by default; ``False`` keeps thrust first): see :mod:`.desaturation` — thrust may rise to keep roll/pitch authority."""
        self.airmode = airmode
        require_structure(airframe, self.kind, 4, 0, False)
        p = airframe.propeller
        self.geometry = make_geometry(airframe)
        self.constant_effectiveness = len(p.k_t_poly) == 1 and len(p.k_q_poly) == 1
        super().__init__(airframe, axis_priority)

    def effectiveness(self, op: OperatingPoint) -> Matrix:
        return effectiveness(self.geometry, self.airframe.propeller, op)
