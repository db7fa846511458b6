"""Square (exactly actuated) allocation: quadrotor, agile fixed-wing, tailsitter, flapping-wing."""

from __future__ import annotations

import numpy as np

from ..airframe import Airframe
from .actuators import advance_ratio, speed_for_thrust
from .base import Allocator, OperatingPoint
from .desaturation import at_limit_flags, force_interval, sequential_desaturation
from .geometry import Matrix


class SquareAllocator(Allocator):
    """Four outputs for four wrench axes: ``x = B(op)⁻¹ w``, limits by sequential desaturation.

    Fast exact inverse: when ``B(op) = B₁ diag(s(op))`` (see :meth:`Allocator.column_scales`),
    ``B(op)⁻¹ = diag(1/s) B₁⁻¹`` with ``B₁⁻¹`` computed once from :meth:`effectiveness`. Otherwise ``B(op)`` is inverted numerically every step. When ``B``
    does not depend on the operating point at all (quadrotor, constant k_t, k_q) it is cached.
    """

    constant_effectiveness = False

    airmode = False  # desaturation.py "air mode": raise the force to keep roll/pitch authority

    def __init__(self, airframe: Airframe, axis_priority=None):
        super().__init__(airframe, axis_priority)
        if self.n != 4:
            raise ValueError(f"{airframe.source_path}: a square allocation needs 4 outputs, has {self.n}")
        self._binv_const = self._binv1 = None
        if self.constant_effectiveness:
            self._b_const = self.effectiveness(self.hover_operating_point())
            self._binv_const = self._numeric_inverse(self._b_const)
        elif self.separable:
            self._b1 = self.effectiveness(self.unit_operating_point())
            self._binv1 = np.linalg.inv(np.array(self._b1, dtype=float)).tolist()  # rows
        # force-only outputs: their B⁻¹ row has no moment part and no other output carries force
        # (throttle of Eq. 69, flapper of Eq. 75-76). Clipping them is then exactly what the
        # sequential desaturation does, so it is done directly (see solve_wrench).
        rows1 = self._binv_const or self._binv1
        self._force_only: tuple[int, ...] = ()
        if rows1 is not None:
            fo = tuple(i for i, r in enumerate(rows1) if r[0] != 0.0 and r[1] == r[2] == r[3] == 0.0)
            if all(rows1[i][0] == 0.0 for i in range(self.n) if i not in fo):
                self._force_only = fo
        self._f_interval = force_interval([r[0] for r in self._binv_const], self.lo, self.hi) \
            if self._binv_const is not None else None
        tol = [1e-9 * (b - a) for a, b in zip(self.lo, self.hi)]  # as desaturation.at_limit_flags
        self._lo_in = tuple(a + t for a, t in zip(self.lo, tol))
        self._hi_in = tuple(b - t for b, t in zip(self.hi, tol))

    @staticmethod
    def _numeric_inverse(b: Matrix) -> tuple[tuple[float, ...], ...]:
        return tuple(map(tuple, np.linalg.inv(np.array(b, dtype=float)).tolist()))  # rows of B⁻¹

    def inverse_rows(self, op: OperatingPoint) -> tuple[tuple[float, ...], ...]:
        """Rows of ``B(op)⁻¹`` (``[i][a]``: variable ``i`` for a unit wrench on axis ``a``)."""
        if self._binv_const is not None:
            return self._binv_const
        if self._binv1 is not None:
            return tuple([(r[0] / s, r[1] / s, r[2] / s, r[3] / s)
                          for r, s in zip(self._binv1, self.column_scales(op))])
        return self._numeric_inverse(self.effectiveness(op))

    def _effectiveness_now(self, op: OperatingPoint) -> Matrix:
        return self._b_const if self._binv_const is not None else self.effectiveness(op)

    def _achieved(self, op: OperatingPoint, x) -> list[float]:
        """``B(op) x``; in the separable case as ``B₁ (s ∘ x)`` — the same matrix, factorised."""
        if self._binv_const is not None:
            b = self._b_const
            x0, x1, x2, x3 = x
        elif self._binv1 is not None:
            b, s = self._b1, self.column_scales(op)
            x0, x1, x2, x3 = x[0] * s[0], x[1] * s[1], x[2] * s[2], x[3] * s[3]
        else:
            b = self.effectiveness(op)
            x0, x1, x2, x3 = x
        return [r[0] * x0 + r[1] * x1 + r[2] * x2 + r[3] * x3 for r in b]

    def _solve(self, f_c, m, op):
        return self.solve_wrench((f_c, m[0], m[1], m[2]), op)

    def steady_solution(self, w) -> tuple[tuple[float, ...], OperatingPoint] | None:
        """``(x, op)``: the exact solution of wrench ``w`` at its own steady operating point — every
        slipstream that of the thrust washing it (Eq. 61, floored, filter settled), every J that of its
        propeller's own speed (Eq. 59 at a constant command) — at the airspeed of the last call; None if it
        leaves a limit. One pass, no iteration: with ``B(op) = B₁ diag(s(op))``, ``y = B₁⁻¹ w = s ∘ x``
        does not depend on ``op`` (propeller thrust ``k_t(0) y``, surface ``δ v_s² = y``)."""
        rows = self._binv_const or self._binv1
        if rows is None:
            return None
        w0, w1, w2, w3 = w
        y = [r[0] * w0 + r[1] * w1 + r[2] * w2 + r[3] * w3 for r in rows]
        x = list(y)
        p, speed, j = self.airframe.propeller, self.airspeed, [0.0] * len(self.rotor_outputs)
        lo, hi = self.lo, self.hi
        thrust = [self._kt0 * y[i] for i in self.rotor_outputs]
        for k, i in enumerate(self.rotor_outputs):
            if self._j_matters:
                u = speed_for_thrust(p, thrust[k], speed)
                j[k] = advance_ratio(speed, u, p.radius_m, p.j_max)
                x[i] = u * u
            if not _within(x[i], lo[i], hi[i]):  # a propeller out of range: no need to look further
                return None
        fo = self.flapper_output
        if fo is not None and not _within(x[fo], lo[fo], hi[fo]):
            return None
        v_s = []
        for k, i in enumerate(self.surface_outputs):
            r = self.slipstreams.source_rotor_of(k)
            v = self.slipstreams.steady(k, thrust[r] if r is not None else y[self.flapper_output], self.longitudinal_speed)
            v_s.append(v)
            x[i] = y[i] / (v * v)
            if not _within(x[i], lo[i], hi[i]):
                return None
        return tuple(x), OperatingPoint(tuple(j), tuple(v_s), self._gamma())


    def solve_wrench(self, w, op: OperatingPoint):
        """``(x, flags, None)`` for wrench ``w`` at ``op``: exact inverse, else sequential desaturation.
        ``flags[i]``: output ``i`` sits on a limit (within 1e-9 of its range)."""
        w0, w1, w2, w3 = w
        if self._binv_const is not None:
            x = [r[0] * w0 + r[1] * w1 + r[2] * w2 + r[3] * w3 for r in self._binv_const]
        elif self._binv1 is not None:
            x = [(r[0] * w0 + r[1] * w1 + r[2] * w2 + r[3] * w3) / si
                 for r, si in zip(self._binv1, self.column_scales(op))]
        else:
            x = None
        lo, hi = self.lo, self.hi
        if x is not None:
            out = None
            for i, xi, a, b in zip(range(self.n), x, self._lo_in, self._hi_in):
                if not a < xi < b:
                    if i not in self._force_only:
                        break
                    out = i
            else:
                if out is None:
                    return tuple(x), self._no_flags, None
                for i in self._force_only:  # only decoupled force outputs at/over a limit: clip them
                    x[i] = lo[i] if x[i] < lo[i] else hi[i] if x[i] > hi[i] else x[i]
                return tuple(x), at_limit_flags(x, lo, hi), None
        x, _ = sequential_desaturation(self.inverse_rows(op), w, lo, hi, self.axis_priority, x, self._f_interval,
                                       airmode=self.airmode)
        return x, at_limit_flags(x, lo, hi), None


def _within(x: float, lo: float, hi: float) -> bool:
    tol = 1e-12 * (hi - lo)
    return lo - tol <= x <= hi + tol
