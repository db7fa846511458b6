"""Flapping-wing allocation (DelFly class, Fig. 6), Sect. 4.2.4, Eq. (73)–(76).

Outputs: the flapping wing (variable: its mean thrust ``g(f)`` in N; signal: frequency
``f = g⁻¹(x)`` in Hz, Eq. 76) and aileron, elevator, rudder (degrees). ``g`` is the airframe's
monotone, invertible flapping map (``Flapper.g``/``g_inv``, airframes/flapping_wing.toml). The surfaces
have no propeller: their slipstream (Eq. 61) is that of the flapping wing, with its commanded thrust
and the disk its wings sweep (``stroke_radius``). ``r_1 × f̂_b`` is kept (zero for a wing at the centre
of mass, as in the paper). Limits: frequency in ``[min, max]`` ↔ thrust in ``[g(min), g(max)]``,
deflections ±max; sequential desaturation as the other square airframes.
"""

from __future__ import annotations

from ..airframe import Airframe
from .base import OperatingPoint
from .geometry import Geometry, Matrix, columns_to_matrix, make_geometry, require_structure, surface_column
from .square import SquareAllocator


def effectiveness(geom: Geometry, op: OperatingPoint) -> Matrix:
    """Eq. (73)–(74): flapper ``[1, r₁ × f̂_b]`` per N of thrust, surface j ``[0, c_j v_s² Σ r × d̂]``."""
    cols: list = [None] * geom.n
    rf = geom.flapper_r_cross_f
    cols[geom.flapper_col] = (1.0, rf[0], rf[1], rf[2])
    for k, out in enumerate(geom.surface_cols):
        v = op.v_s[k]
        cols[out] = surface_column(geom.surface_c[k] * v * v, geom.surface_arm[k])
    return columns_to_matrix(cols)


class FlappingWingAllocator(SquareAllocator):
    kind = "flapping_wing"

    def __init__(self, airframe: Airframe, axis_priority=None):
        require_structure(airframe, self.kind, 0, 3, True)
        self.geometry = make_geometry(airframe)
        super().__init__(airframe, axis_priority)

    def effectiveness(self, op: OperatingPoint) -> Matrix:
        return effectiveness(self.geometry, op)
