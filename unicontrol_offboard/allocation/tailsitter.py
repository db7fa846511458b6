"""Tailsitter allocation (Fig. 5), Sect. 4.2.3, Eq. (70)–(72).

Outputs: two propellers (x = u², RPM²) and two elevons (degrees). Table 1: ``f̂_b = [1, 0, 0]``;
propeller 1 reacts ``+k_q f̂_b``, propeller 2 ``−k_q f̂_b`` (Eq. 70). Each elevon is washed by its own
propeller (Sect. 4.1.2: surface 3 ← thruster 1, surface 4 ← thruster 2), so the two slipstreams are
filtered separately. Roll comes from the propeller torques and the elevons, pitch from the elevons,
yaw from differential thrust. The 4×4 ``B(op)`` is inverted exactly by column scaling (see
:class:`~.square.SquareAllocator`); limits by sequential desaturation.

**While the slipstreams settle.** Force and yaw fix the two thrusts (the only actuators on those rows of
Eq. 71–72), so a yaw moment also splits the slipstreams: the elevon behind the faster propeller gains
authority. A wrench can fit within the limits at its own steady slipstreams and still saturate an elevon
at the current (filtered) ones. The default priority (thrust, roll+pitch, yaw) would then drop the yaw
for the last bit of roll/pitch, which keeps the thrusts equal and the slipstreams even: a saturated
fixed point the allocation never leaves. So when the wrench fits at its steady operating point
(:meth:`~.square.SquareAllocator.steady_solution`) but not at the current one, yaw goes before roll and
pitch: the propellers get the steady solution's thrusts at once, the slipstreams move to it (2 Hz filter)
and the elevons come back within their limits; meanwhile roll and pitch are scaled down together. A
wrench that does not fit even in steady state keeps the default priority.
"""

from __future__ import annotations

from ..airframe import Airframe, Propeller
from .base import OperatingPoint
from .desaturation import at_limit_flags, sequential_desaturation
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
        rest = [tuple(a for a in g if a != 3) for g in self.axis_priority[1:]]
        self.settling_priority = ((0,), (3,)) + tuple(g for g in rest if g)  # yaw right after the force

    def effectiveness(self, op: OperatingPoint) -> Matrix:
        return effectiveness(self.geometry, self.airframe.propeller, op)

    def _solve(self, f_c, m, op):
        w = (f_c, m[0], m[1], m[2])
        x, flags, feasible = self.solve_wrench(w, op)
        if True in flags and self.steady_solution(w) is not None:  # saturated only until the slipstreams settle
            x, _ = sequential_desaturation(self.inverse_rows(op), w, self.lo, self.hi, self.settling_priority)
            flags = at_limit_flags(x, self.lo, self.hi)
        return x, flags, feasible
