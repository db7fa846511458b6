"""Tilt-wing allocation (Vahana class, Figs. 7–8), Sect. 4.2.5, Eq. (77)–(78), solved as a QP.

Ten outputs: eight propellers (x = u², RPM²) and two rear-wing surfaces (degrees). The wing tilt γ is
prescribed per step (:meth:`TiltWingAllocator.set_tilt`, Sect. 4.2.5). Table 1: ``f̂_b = [cos γ, 0,
−sin γ]``, ``d̂_9 = [sin γ, 0, cos γ]``, ``d̂_10 = −d̂_9``. Everything on the wings turns with them about
the body y axis: the file gives the surface directions at γ = 90° (``DATA_TILT_DEG``) and they are
rotated by ``R_y(γ − 90°)`` (which maps [0, 0, −1] to f̂_b(γ) and d̂_9(90°) = [1, 0, 0] to d̂_9(γ)).
Propeller and surface positions are taken on the wing pivots, so they do not move with γ. Eq. (77)–(78)
print ``u_j^s`` for the propellers where Eq. (58) has ``u_j^s²``; we use ``u²`` (the constraints are
linear in it, as the paper's "linear constraints in the design variables" requires).

QP (solved with the ``daqp`` package; formulation ours):

* variables ``z = x / s`` with ``s_j = u_max²`` (propellers) or ``δ_max`` (surfaces), so every variable
  is O(1): ``z ∈ [u_idle²/u_max², 1]`` or ``[−1, 1]``;
* objective ``½ Σ (w_j z_j)²`` — the paper's weighted norm of the inputs, normalised by each input's
  range; weights ``w_j`` are data (default 1);
* constraints ``B(op) x = [f^c, m^c]`` as equalities (rows scaled by 1/(m g) and 1/(m g L) for
  conditioning only) and the box limits as simple bounds.

When no limit is active the result is the unconstrained weighted least-norm solution
``x = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹w`` with ``W = diag((w_j/s_j)²)``. When the wrench cannot be met within the
limits (daqp reports infeasible) the result says ``feasible=False`` and is the best achievable one,
lexicographically by the axis priority (default thrust, then roll+pitch, then yaw): for each group in
turn, minimise the squared (scaled) error of that group's axes plus ``ε ½ Σ (w_j z_j)²``, within the
box and keeping the already-achieved values of the previous groups as equalities (first tried in one
QP with all but the last group exact, the usual case of an unreachable yaw).
"""

from __future__ import annotations

import math

import daqp
import numpy as np

from ..airframe import Airframe, Propeller
from ..control.types import NonFiniteInputError
from ..frames import GRAVITY_M_S2, Vec3, cross
from .base import Allocator, OperatingPoint
from .geometry import Geometry, Matrix, columns_to_matrix, make_geometry, require_structure, rotor_column, \
    surface_column
from .tilt_wing_slipstream import SlipstreamCoupling, consistent_answer, steady_answer

DATA_TILT_DEG = 90.0  # tilt at which airframes/tilt_wing.toml gives the surface directions
EQUALITY = 5  # daqp constraint sense


def force_axis(gamma_rad: float) -> Vec3:
    """Table 1: ``f̂_b(γ) = [cos γ, 0, −sin γ]``."""
    return (math.cos(gamma_rad), 0.0, -math.sin(gamma_rad))


def rotate_with_wing(v: Vec3, gamma_rad: float) -> Vec3:
    """``R_y(γ − 90°) v``: a wing-fixed direction given at γ = 90° seen at tilt γ."""
    a = gamma_rad - math.radians(DATA_TILT_DEG)
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2])


def tilt_geometry(af: Airframe, gamma_rad: float) -> Geometry:
    """Geometry at tilt γ: f̂_b(γ) and the surface arms ``Σ r × d̂(γ)``."""
    arms = []
    for s in af.surfaces:
        mx = my = mz = 0.0
        for f in s.forces:
            m = cross(f.position_m, rotate_with_wing(f.direction, gamma_rad))
            mx, my, mz = mx + m[0], my + m[1], mz + m[2]
        arms.append((mx, my, mz))
    return make_geometry(af, force_axis(gamma_rad), arms)


def effectiveness(geom: Geometry, prop: Propeller, op: OperatingPoint) -> Matrix:
    """Eq. (77)–(78): propeller j ``[k_t, r_j × k_t f̂ ± k_q f̂]`` (per u²), surface j
    ``[0, r_j × c_j v_s,j² d̂_j]`` (per degree), with ``geom`` = :func:`tilt_geometry` at ``op.gamma_rad``."""
    cols: list = [None] * geom.n
    for k, out in enumerate(geom.rotor_cols):
        j = op.j[k]
        cols[out] = rotor_column(prop.k_t(j), prop.k_q(j), geom.rotor_spin[k], geom.rotor_r_cross_f[k], geom.f_hat)
    for k, out in enumerate(geom.surface_cols):
        v = op.v_s[k]
        cols[out] = surface_column(geom.surface_c[k] * v * v, geom.surface_arm[k])
    return columns_to_matrix(cols)


class TiltWingAllocator(Allocator):
    kind = "tilt_wing"

    def __init__(self, airframe: Airframe, axis_priority=None, weights=None, regularization: float = 1e-7):
        require_structure(airframe, self.kind, 8, 2, False)
        self._gamma_rad = math.radians(airframe.tilt_deg)
        self._f_hat = force_axis(self._gamma_rad)
        self._geom_gamma, self._geom = None, None
        super().__init__(airframe, axis_priority)
        n = self.n
        self.scale = np.array([abs(h) for h in self.hi])
        self.z_lo = np.array(self.lo) / self.scale
        self.z_hi = np.array(self.hi) / self.scale
        w = np.ones(n) if weights is None else np.asarray(weights, dtype=float)
        if w.shape != (n,) or not np.all(np.isfinite(w)) or not np.all(w > 0.0):
            raise ValueError(f"tilt-wing QP weights must be {n} positive numbers, got {weights!r}")
        self.weights = w
        self.H = np.diag(w * w)
        self.regularization = float(regularization)
        arm = max(math.hypot(*r.position_m) for r in airframe.rotors)
        for s in airframe.surfaces:
            arm = max([arm] + [math.hypot(*f.position_m) for f in s.forces])
        mg = airframe.mass_kg * GRAVITY_M_S2
        self.row_scale = np.array([1.0 / mg] + [1.0 / (mg * arm)] * 3)
        self._f0 = np.zeros(n)
        self._sense = np.array([0] * n + [EQUALITY] * 4, dtype=np.int32)
        self._sense_box = np.zeros(n, dtype=np.int32)
        self._bu = np.concatenate((self.z_hi, np.zeros(4)))
        self._bl = np.concatenate((self.z_lo, np.zeros(4)))
        tol = 1e-9 * (self.z_hi - self.z_lo)  # as desaturation.at_limit_flags
        self._z_lo_in, self._z_hi_in = self.z_lo + tol, self.z_hi - tol
        self._b1_gamma, self._b1, self._a1, self._b1_ends = None, None, None, None
        self._h_reg = self.regularization * self.H
        self._groups = [list(g) for g in self.axis_priority]
        self._row_index: dict = {}
        self._buffers: dict = {}
        self._no_rows = np.zeros((0, n))
        self._x_np, self._x_tuple = np.zeros(n), None
        self._coupling = SlipstreamCoupling(self)

    # ------------------------------------------------------------------------------- tilt
    def set_tilt(self, gamma_rad: float) -> None:
        """Prescribe the wing tilt γ (rad, 0 = cruise, π/2 = hover) for the following steps."""
        if not math.isfinite(gamma_rad):
            raise NonFiniteInputError(f"wing tilt is not finite: {gamma_rad!r}")
        if not -1e-9 <= gamma_rad <= math.pi / 2 + 1e-9:
            raise ValueError(f"wing tilt {math.degrees(gamma_rad):.3f} deg is outside [0, 90] deg")
        self._gamma_rad = float(gamma_rad)
        self._f_hat = force_axis(self._gamma_rad)

    @property
    def gamma_rad(self) -> float:
        return self._gamma_rad

    def _gamma(self) -> float:
        return self._gamma_rad

    def geometry_at(self, gamma_rad: float) -> Geometry:
        if gamma_rad != self._geom_gamma:
            self._geom, self._geom_gamma = tilt_geometry(self.airframe, gamma_rad), gamma_rad
        return self._geom

    def effectiveness(self, op: OperatingPoint) -> Matrix:
        return effectiveness(self.geometry_at(op.gamma_rad), self.airframe.propeller, op)

    # -------------------------------------------------------------------------------- QP
    def _scaled_matrix(self, op: OperatingPoint) -> np.ndarray:
        """``B(op)`` in QP scaling (columns × s, rows × row_scale). Separable case: from
        ``B₁(γ) diag(s(op))`` with ``B₁(γ)`` cached per tilt."""
        if not self.separable:
            return np.array(self.effectiveness(op)) * self.scale * self.row_scale[:, None]
        if op.gamma_rad != self._b1_gamma:
            self._b1 = self.unit_matrix(op.gamma_rad)
            self._a1 = self._b1 * self.scale * self.row_scale[:, None]
            self._b1_gamma = op.gamma_rad
        return self._a1 * np.array(self.column_scales(op))

    def unit_matrix(self, gamma_rad: float) -> np.ndarray:
        """``B₁(γ)`` = effectiveness at J = 0, v_s = 1 m/s. f̂_b(γ) and d̂(γ) are linear in (cos γ, sin γ)
        and the force row does not depend on γ, so ``B₁(γ) = [F; cos γ M(0°) + sin γ M(90°)]`` with F, M
        taken once from :func:`effectiveness` at γ = 0° and 90° (exact; checked by the tests)."""
        if self._b1_ends is None:
            b0 = np.array(self.effectiveness(self.unit_operating_point_at(0.0)))
            b90 = np.array(self.effectiveness(self.unit_operating_point_at(math.pi / 2)))
            self._b1_ends = (b0, b90)
        b0, b90 = self._b1_ends
        out = math.cos(gamma_rad) * b0 + math.sin(gamma_rad) * b90
        out[0] = b0[0]
        return out

    def unit_operating_point_at(self, gamma_rad: float) -> OperatingPoint:
        return OperatingPoint((0.0,) * 8, (1.0,) * len(self.airframe.surfaces), gamma_rad)

    def _solve(self, f_c, m, op):
        a = self._scaled_matrix(op)
        wz = np.array((f_c, m[0], m[1], m[2])) * self.row_scale
        n = self.n
        bu, bl = self._bu, self._bl
        bu[n:] = wz
        bl[n:] = wz
        z, _, flag, _ = daqp.solve(self.H, self._f0, a, bu, bl, self._sense)
        feasible = flag >= 1
        slip = (self.z_lo, self.z_hi, op.v_s, self.longitudinal_speed ** 2, self.column_scales(op)) if op.v_s else None
        if feasible and slip:  # keep the answer consistent with the slipstream it makes (tilt_wing_slipstream.py)
            z = consistent_answer(self._coupling, self.H, a, wz, z, *slip)
        elif not feasible:
            z = steady_answer(self._coupling, self.H, a, wz, *slip) if slip else None
            if z is None:
                z = self._best_achievable(a, wz)
        z = np.minimum(np.maximum(z, self.z_lo), self.z_hi)
        flags = tuple(((z <= self._z_lo_in) | (z >= self._z_hi_in)).tolist())
        x = z * self.scale
        self._x_np, self._x_tuple = x, tuple(x.tolist())
        return self._x_tuple, flags, feasible

    def _achieved(self, op: OperatingPoint, x) -> list[float]:
        if self.separable and op.gamma_rad == self._b1_gamma:  # B(op) x = B₁(γ) (s ∘ x)
            xa = self._x_np if x is self._x_tuple else np.asarray(x, dtype=float)
            return (self._b1 @ (np.array(self.column_scales(op)) * xa)).tolist()
        return super()._achieved(op, x)

    def _rows(self, axes: list[int]):
        """Index for the rows ``axes`` of a 4-row array: a slice (a view) when contiguous."""
        key = tuple(axes)
        r = self._row_index.get(key)
        if r is None:
            r = slice(axes[0], axes[-1] + 1) if axes == list(range(axes[0], axes[-1] + 1)) else list(axes)
            self._row_index[key] = r
        return r

    def _stage(self, a: np.ndarray, wz: np.ndarray, group: list[int], rows: list[int],
               beq: np.ndarray | None) -> np.ndarray | None:
        """min ½‖(a z − wz)_group‖² + ε ½ zᵀHz  s.t. box and ``a[rows] z = beq``; None if daqp fails."""
        g = self._rows(group)
        ag = a[g]
        h = ag.T @ ag + self._h_reg
        f = -(ag.T @ wz[g])
        k = len(rows)
        if k:
            bu, bl, sense = self._stage_buffers(k)
            bu[self.n:] = beq
            bl[self.n:] = beq
            sol, _, flag, _ = daqp.solve(h, f, a[self._rows(rows)], bu, bl, sense)
        else:
            sol, _, flag, _ = daqp.solve(h, f, self._no_rows, self.z_hi, self.z_lo, self._sense_box)
        return np.minimum(np.maximum(sol, self.z_lo), self.z_hi) if flag >= 1 else None

    def _stage_buffers(self, k: int):
        buf = self._buffers.get(k)
        if buf is None:
            buf = (np.concatenate((self.z_hi, np.zeros(k))), np.concatenate((self.z_lo, np.zeros(k))),
                   np.array([0] * self.n + [EQUALITY] * k, dtype=np.int32))
            self._buffers[k] = buf
        return buf

    def _best_achievable(self, a: np.ndarray, wz: np.ndarray) -> np.ndarray:
        """Lexicographic least-squares wrench error by axis priority (module docstring).

        Shortcut for the common case (only the last group — yaw — out of reach): one QP with every
        other group met exactly and the last group's error minimised. If that is infeasible too, the
        groups are taken one at a time."""
        groups = self._groups
        head = [ax for g in groups[:-1] for ax in g]
        z = self._stage(a, wz, groups[-1], head, wz[self._rows(head)])
        if z is not None:
            return z
        # the first group is the force axis alone (check_priority): over the box its row spans an
        # interval, so its best achievable value is the clamped command — no QP needed
        r0 = a[0]
        f_lo = float(np.minimum(r0 * self.z_lo, r0 * self.z_hi).sum())
        f_hi = float(np.maximum(r0 * self.z_lo, r0 * self.z_hi).sum())
        rows, beq, z = [0], np.array([min(max(float(wz[0]), f_lo), f_hi)]), None
        for g in groups[1:]:
            sol = self._stage(a, wz, g, rows, beq)
            if sol is None:  # numerical trouble: keep what the previous groups achieved
                break
            z, rows = sol, rows + g
            beq = a[self._rows(rows)] @ z
        if z is None:
            z = self._stage(a, wz, groups[0], [], None)
            if z is None:
                z = np.minimum(np.maximum(np.zeros(self.n), self.z_lo), self.z_hi)
        return z
