"""Tilt-wing QP and the slipstream its own answer makes (Eq. 61 in the QP of Sect. 4.2.5).

Each rear-wing surface is washed by one propeller (``slipstream_rotor``: motors 5 and 8). The QP of
:mod:`.tilt_wing` sees a surface's effectiveness at the current (filtered) slipstream only, and its
least-norm answer is free to turn that propeller down. The slipstream then decays, the surface loses
authority, and the loop can settle on an answer that misses the wrench (surface at its limit, propeller
low) although an answer within the limits exists. Two rules keep the answer consistent with its own
slipstream. Notation: ``z`` the QP's scaled variables (``x = s z``), surface ``k`` at output ``i``
washed by rotor output ``r`` with thrust ``T_r = g_r z_r`` (``g_r = k_t(J_r) s_r``), ``κ = 2/(ρA)``,
``v`` the current and ``v_f`` the floor slipstream (Sect. 4.1.2).

* **Consistency.** Once the filter settles, surface ``k`` has ``v_ss² = max(v_f², v_bl² + κ T_r)``
  (Eq. 61, floored). Its moment ``δ v²`` fits there iff ``|z_i| v² ≤ max(v_f², v_bl² + κ g_r z_r)``.
  When the QP's answer breaks this, the QP is solved again with the linear branch as two rows,
  ``±z_i − (κ g_r / v²) z_r ≤ v_bl² / v²``.
* **Steady QP.** When the wrench does not fit at the current slipstreams, the QP is posed at steady
  state: surface ``k``'s variable becomes ``η_k = z_i v² / v_f²`` (its moment in units of the moment at
  full deflection in the floor slipstream; column scaled by ``v_f²/v²``), bounded by its own propeller's
  slipstream, ``±η_k − (κ g_r / v_f²) z_r ≤ v_bl² / v_f²``. The answer's propeller speeds are commanded;
  the surfaces get ``z_i = η_k v_f² / v²`` clipped to their limits, and the slipstreams move to where
  the wrench fits. (That bound is the linear branch of Eq. 61 alone; a steady answer that needs the floor
  for a lightly loaded propeller — hover, a surface asked for more than its propeller's own slipstream
  carries — is not searched for: one QP per infeasible step, then the best achievable as before.)
"""

from __future__ import annotations

import daqp
import numpy as np

EQUALITY = 5  # daqp constraint sense
INF = 1e30
CONSISTENCY_TOL = 1e-9  # relative


class SlipstreamCoupling:
    """The surface ↔ source-propeller pairs of a tilt-wing allocator and the rows built from them."""

    def __init__(self, alloc):
        self.n = alloc.n
        self.scale = tuple(float(v) for v in alloc.scale)
        self.kt0 = alloc.airframe.propeller.k_t(0.0)
        self.pairs = []  # (surface output i, rotor output r, v_floor², κ)
        for k, i in enumerate(alloc.surface_outputs):
            floor, kappa = alloc.slipstreams.model(k)
            self.pairs.append((i, alloc.rotor_outputs[alloc.slipstreams.source_rotor_of(k)], floor * floor, kappa))

    def thrust_gain(self, scales, r: int) -> float:
        """Thrust per unit ``z_r`` (N): ``k_t(J_r) s_r``."""
        return self.kt0 * scales[r] * self.scale[r]

    def inconsistent(self, z, v_s, v_bl2: float, scales) -> list[int]:
        """Surfaces whose moment in answer ``z`` would not fit at its own steady slipstream."""
        zl, out = z.tolist(), []
        for k, (i, r, f2, kappa) in enumerate(self.pairs):
            have = v_bl2 + kappa * self.kt0 * scales[r] * self.scale[r] * zl[r]
            v = v_s[k]
            if abs(zl[i]) * v * v > (have if have > f2 else f2) * (1.0 + CONSISTENCY_TOL):
                out.append(k)
        return out

    def rows(self, ks, c, v_bl2: float, scales) -> tuple[np.ndarray, np.ndarray]:
        """Rows ``±z_i − (κ g_r / c_k) z_r ≤ v_bl² / c_k`` for the surfaces ``ks`` (module docstring)."""
        a = np.zeros((2 * len(ks), self.n))
        ub = np.empty(2 * len(ks))
        for m, k in enumerate(ks):
            i, r, _, kappa = self.pairs[k]
            for row, sign in ((2 * m, 1.0), (2 * m + 1, -1.0)):
                a[row, i] = sign
                a[row, r] = -kappa * self.thrust_gain(scales, r) / c[k]
                ub[row] = v_bl2 / c[k]
        return a, ub


def solve_with_rows(h, a_eq, w_eq, z_lo, z_hi, a_in, ub_in):
    """``min ½ zᵀHz`` s.t. ``a_eq z = w_eq``, box, ``a_in z ≤ ub_in``; None unless daqp solves it."""
    n, k = a_eq.shape[1], a_in.shape[0]
    a = np.vstack((a_eq, a_in))
    bu = np.concatenate((z_hi, w_eq, ub_in))
    bl = np.concatenate((z_lo, w_eq, np.full(k, -INF)))
    sense = np.array([0] * n + [EQUALITY] * len(w_eq) + [0] * k, dtype=np.int32)
    z, _, flag, _ = daqp.solve(h, np.zeros(n), a, bu, bl, sense)
    return np.minimum(np.maximum(z, z_lo), z_hi) if flag >= 1 else None


def consistent_answer(cp: SlipstreamCoupling, h, a, wz, z, z_lo, z_hi, v_s, v_bl2, scales):
    """The QP's answer ``z``, or (when it breaks consistency) the QP re-solved with the linear rows."""
    bad = cp.inconsistent(z, v_s, v_bl2, scales)
    if not bad:
        return z
    a_in, ub = cp.rows(bad, [v * v for v in v_s], v_bl2, scales)
    z2 = solve_with_rows(h, a, wz, z_lo, z_hi, a_in, ub)
    return z if z2 is None else z2


def steady_answer(cp: SlipstreamCoupling, h, a, wz, z_lo, z_hi, v_s, v_bl2, scales):
    """Steady QP of the module docstring: ``z`` with the propellers of the steady answer and the surfaces
    clipped at the current slipstream, or None when the wrench does not fit there either."""
    a_s = a.copy()
    lo, hi = z_lo.copy(), z_hi.copy()
    nk = len(cp.pairs)
    for k, (i, r, f2, kappa) in enumerate(cp.pairs):
        a_s[:, i] *= f2 / (v_s[k] * v_s[k])
        top = (v_bl2 + kappa * cp.thrust_gain(scales, r) * z_hi[r]) / f2  # its propeller at full thrust
        lo[i], hi[i] = -top, top
    a_in, ub = cp.rows(range(nk), [f2 for (_, _, f2, _) in cp.pairs], v_bl2, scales)
    eta = solve_with_rows(h, a_s, wz, lo, hi, a_in, ub)
    if eta is None:
        return None
    z = eta.copy()
    for k, (i, _, f2, _) in enumerate(cp.pairs):
        z[i] = eta[i] * f2 / (v_s[k] * v_s[k])
    return np.minimum(np.maximum(z, z_lo), z_hi)
