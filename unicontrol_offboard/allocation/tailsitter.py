"""Tailsitter allocation (Fig. 5), Sect. 4.2.3, Eq. (70)–(72).

Outputs: two propellers (x = u², RPM²) and two elevons (degrees). Table 1: ``f̂_b = [1, 0, 0]``;
propeller 1 reacts ``+k_q f̂_b``, propeller 2 ``−k_q f̂_b`` (Eq. 70). Each elevon is washed by its own
propeller (Sect. 4.1.2: surface 3 ← thruster 1, surface 4 ← thruster 2), so the two slipstreams are
filtered separately. Roll comes from the propeller torques and the elevons, pitch from the elevons,
yaw from differential thrust. The 4×4 ``B(op)`` is inverted exactly by column scaling (see
:class:`~.square.SquareAllocator`); limits by sequential desaturation.
"""

from __future__ import annotations

from ..airframe import Airframe, Propeller
from .base import OperatingPoint
from .geometry import Geometry, Matrix, columns_to_matrix, make_geometry, require_structure, rotor_column, \
    surface_column
from .square import SquareAllocator


def effectiveness(geom: Geometry, prop: Propeller, op: OperatingPoint) -> Matrix:
    """Eq. (70)–(71): propeller j ``[k_t, r_j × k_t f̂ ± k_q f̂]``, elevon j ``[0, r_j × c_j v_s,j² d̂_j]``."""
    cols: list = [None] * geom.n
    for k, out in enumerate(geom.rotor_cols):
        j = op.j[k]
        cols[out] = rotor_column(prop.k_t(j), prop.k_q(j), geom.rotor_spin[k], geom.rotor_r_cross_f[k], geom.f_hat)
    for k, out in enumerate(geom.surface_cols):
        v = op.v_s[k]
        cols[out] = surface_column(geom.surface_c[k] * v * v, geom.surface_arm[k])
    return columns_to_matrix(cols)


class TailsitterAllocator(SquareAllocator):
    kind = "tailsitter"

    def __init__(self, airframe: Airframe, axis_priority=None):
        require_structure(airframe, self.kind, 2, 2, False)
        self.geometry = make_geometry(airframe)
        super().__init__(airframe, axis_priority)

    def effectiveness(self, op: OperatingPoint) -> Matrix:
        return effectiveness(self.geometry, self.airframe.propeller, op)
