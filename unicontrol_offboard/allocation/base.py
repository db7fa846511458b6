"""The common allocation interface (Sect. 4): the per-step machinery shared by every airframe.

Wrench ``w = [f^c, m_x, m_y, m_z]`` — force along f̂_b (N) and moment in F_b (FRD, N·m), Eq. (63).
Effectiveness variables ``x`` (one per output, in ``airframe.outputs`` order, the paper's choice):

* propeller: ``u²`` in RPM² (Eq. 58 is linear in u²),
* control surface: deflection in degrees (Eq. 60),
* flapping surface: its mean thrust ``g(u)`` in N (Eq. 62); the frequency is ``g⁻¹(x)`` (Eq. 76).

Each airframe module defines its effectiveness ``B(op)`` (``w = B x``) exactly once, as a pure
function of its geometry and the operating point ``op`` (advance ratios J, slipstream speeds v_s,
wing tilt γ). Allocation, achieved wrench, tests and the CLI all use that function.

Per call of :meth:`Allocator.allocate` (``dt`` = time since the previous call):

1. advance each slipstream filter by ``dt`` (input held since the previous call, exact ZOH), floor it
   at the hover slipstream → ``v_s``; J of each propeller → ``op`` (see below);
2. solve for ``x`` within the limits (airframe module: square inverse + sequential desaturation, or
   the tilt-wing QP);
3. achieved wrench ``B(op) x``; signals, PX4-normalised signals; remember the thrusts (for J) and the
   slipstream of the commanded thrusts (Eq. 61, next filter input).

Advance ratio: Eq. (59) takes J from the previous step's speed. Iterated at a constant command that is
``u_k = sqrt(T / k_t(J(u_{k−1})))``, whose multiplier ``J k_t'(J) / (2 k_t)`` is below −1 for J > 0.48
with Table 1's k_t: the speed alternates between two values (period 2) instead of settling. We use the
J at which the previous step's *thrust* is produced at the current airspeed — Eq. (58a) and (59) solved
together for the speed (:func:`~.actuators.speed_for_thrust`). The thrust of a square airframe does not
depend on J (``k_t(J) x`` is fixed by the wrench), so at a constant command J is consistent with the
speed from the second step on and the thrust equals the command; a changing command lags one step, as
in Eq. (59). A propeller that sat on a limit keeps Eq. (59) as printed: its speed is the limit.

Normalisation (PX4 outputs): motors ``(rpm − idle)/(max − idle)`` ∈ [0, 1] (linear in speed),
servos ``δ/δ_max`` ∈ [−1, 1], flapper ``f/f_max``.
"""

from __future__ import annotations

import math
import operator
from typing import Sequence

import numpy as np

from ..airframe import Airframe
from ..control.types import NonFiniteInputError
from ..frames import Vec3
from .actuators import advance_ratio, speed_for_thrust, thrust_is_monotone
from .desaturation import DEFAULT_AXIS_PRIORITY, check_priority
from .geometry import Matrix
from .results import AllocationResult, OperatingPoint
from .slipstreams import Slipstreams


def _raise_nonfinite(f_c, m_c, v_b, dt) -> None:
    for name, vals in (("f_c", (f_c,)), ("m_c", m_c), ("v_b", v_b), ("dt", (dt,))):
        for v in vals:
            if not math.isfinite(v):
                raise NonFiniteInputError(f"allocation input {name} contains a non-finite value: {tuple(vals)!r}")
    raise NonFiniteInputError("allocation inputs overflow")


class Allocator:
    """Base class: state (filters, previous speeds) and the per-step template. Subclasses give
    :meth:`effectiveness` and :meth:`_solve`."""

    kind = ""

    def __init__(self, airframe: Airframe, axis_priority: Sequence[Sequence[int]] | None = None):
        af = self.airframe = airframe
        if not hasattr(self, "_f_hat"):
            self._f_hat: Vec3 = af.force_axis_b
        self.axis_priority = check_priority(axis_priority or DEFAULT_AXIS_PRIORITY)
        self.names = af.outputs
        idx = {name: i for i, name in enumerate(af.outputs)}
        self.n = len(af.outputs)
        self.rotor_outputs = tuple(idx[r.name] for r in af.rotors)
        self.surface_outputs = tuple(idx[s.name] for s in af.surfaces)
        self.flapper_output = idx[af.flapper.name] if af.flapper is not None else None
        p, fl = af.propeller, af.flapper
        lo, hi, units = [0.0] * self.n, [0.0] * self.n, [""] * self.n
        for i in self.rotor_outputs:
            lo[i], hi[i], units[i] = p.idle_rpm ** 2, p.max_rpm ** 2, "RPM"
        for s, i in zip(af.surfaces, self.surface_outputs):
            lo[i], hi[i], units[i] = -s.max_deflection_deg, s.max_deflection_deg, "deg"
        if fl is not None:
            i = self.flapper_output
            lo[i], hi[i], units[i] = fl.g(fl.min_hz), fl.g(fl.max_hz), "Hz"
        self.lo, self.hi, self.units = tuple(lo), tuple(hi), tuple(units)
        self._kind_of = tuple("r" if i in self.rotor_outputs else "s" if i in self.surface_outputs else "f"
                              for i in range(self.n))
        self._no_flags = (False,) * self.n
        self.slipstreams = Slipstreams(af, idx)  # Eq. (61): sources, hover floors, filters
        self._has_surfaces = len(self.slipstreams) > 0
        # fast paths: J only matters when k_t or k_q is a polynomial in J (else it is not computed and
        # reported as 0); with neither J nor slipstream the operating point is a constant.
        self._j_matters = p is not None and (len(p.k_t_poly) > 1 or len(p.k_q_poly) > 1)
        if self._j_matters and not thrust_is_monotone(p):
            raise ValueError(f"{af.source_path}: propeller k_t(J) must give a thrust k_t(J(u)) u^2 that rises with "
                             "the speed u (k_t > 0 and 2 k_t - J k_t' > 0 on [0, j_max]), else Eq. (58)-(59) "
                             "have no unique speed for a thrust")
        self._j_zero = (0.0,) * len(af.rotors)
        self._all_rotors = len(self.rotor_outputs) == self.n
        if self._all_rotors:
            self._idle_rpm, self._inv_rpm_range = p.idle_rpm, 1.0 / (p.max_rpm - p.idle_rpm)
        self.separable = p is None or _proportional(p.k_q_poly, p.k_t_poly)
        self._kt0 = p.k_t(0.0) if p is not None else 1.0
        self._scales_op, self._scales = None, None
        self._const_op = None
        if not self._j_matters and not self._has_surfaces and self._gamma() is None:
            self._const_op = OperatingPoint(self._j_zero, (), None)
        self.reset()

    # ---------------------------------------------------------------------------------------- api
    @property
    def force_axis_b(self) -> Vec3:
        """f̂_b, the body force axis (tilt-wing: at the current tilt γ)."""
        return self._f_hat

    @property
    def operating_point(self) -> OperatingPoint | None:
        """The operating point of the last :meth:`allocate` call (None after :meth:`reset`)."""
        return self._op

    def reset(self) -> None:
        """Forget the previous speeds and the slipstream filter state (next call starts settled)."""
        self._started = False
        self._op: OperatingPoint | None = None
        self._prev_sig: tuple[float, ...] = (0.0,) * self.n
        self._v_bl = 0.0
        self._speed = 0.0
        self._prev_thrust = [0.0] * len(self.airframe.rotors)
        self._prev_pinned = [False] * len(self.airframe.rotors)

    def effectiveness(self, op: OperatingPoint) -> Matrix:  # pragma: no cover - abstract
        raise NotImplementedError

    def effectiveness_matrix(self, op: OperatingPoint | None = None) -> np.ndarray:
        """``B(op)`` as a 4×n array (rows force, roll, pitch, yaw; columns in output order)."""
        if op is None:
            op = self._op if self._op is not None else self.hover_operating_point()
        return np.array(self.effectiveness(op), dtype=float)

    def hover_operating_point(self) -> OperatingPoint:
        """J = 0 and every slipstream at its hover floor (γ as currently set)."""
        return OperatingPoint((0.0,) * len(self.airframe.rotors), self.slipstreams.hover(), self._gamma())

    def column_scales(self, op: OperatingPoint) -> list[float]:
        """``s(op)`` with ``B(op) = B₁ diag(s(op))``, ``B₁ = B(unit_operating_point())``.

        Each column of ``B`` is a fixed vector times one scalar of the operating point: ``k_t(J_j)``
        for a propeller (exactly so when ``k_q(J)/k_t(J)`` is constant — true of all Table 1 data;
        ``separable`` says whether it holds), ``c v_s²`` for a surface (Eq. 60), 1 for a flapper.
        Tests check the factorisation against :meth:`effectiveness`."""
        if op is self._scales_op:
            return self._scales
        s = [1.0] * self.n
        if self._j_matters:
            p = self.airframe.propeller
            for k, i in enumerate(self.rotor_outputs):
                s[i] = p.k_t(op.j[k]) / self._kt0
        for k, i in enumerate(self.surface_outputs):
            v = op.v_s[k]
            s[i] = v * v
        self._scales_op, self._scales = op, s
        return s

    @property
    def longitudinal_speed(self) -> float:
        """``v_bl`` of the last call (m/s, along f̂_b)."""
        return self._v_bl

    @property
    def airspeed(self) -> float:
        """``||v_b||`` of the last call (m/s; kept only when k_t or k_q depends on J, else 0)."""
        return self._speed

    def unit_operating_point(self) -> OperatingPoint:
        """J = 0 for every rotor, v_s = 1 m/s for every surface (γ as currently set)."""
        return OperatingPoint((0.0,) * len(self.airframe.rotors), (1.0,) * len(self.airframe.surfaces), self._gamma())

    def variables(self, signals: Sequence[float]) -> tuple[float, ...]:
        """Signals (RPM / deg / Hz) → effectiveness variables (RPM² / deg / N)."""
        fl = self.airframe.flapper
        return tuple(u * u if k == "r" else (fl.g(u) if k == "f" else float(u))
                     for u, k in zip(signals, self._kind_of))

    def allocate(self, f_c: float, m_c: Sequence[float], v_b: Sequence[float], dt: float) -> AllocationResult:
        """One allocation step for force ``f_c`` (N along f̂_b) and moment ``m_c`` (N·m, FRD) at body
        velocity ``v_b`` (m/s, FRD); ``dt`` (s) is the time since the previous call."""
        mx, my, mz = m_c
        vx, vy, vz = v_b
        if not math.isfinite(f_c + mx + my + mz + vx + vy + vz + dt):
            _raise_nonfinite(f_c, m_c, v_b, dt)
        if not dt > 0.0:
            raise ValueError(f"allocation dt must be positive, got {dt!r}")
        m = (float(mx), float(my), float(mz))
        op = self._advance(float(f_c), vx, vy, vz, dt)
        x, flags, feasible = self._solve(float(f_c), m, op)
        return self._finish(float(f_c), m, op, x, flags, feasible)

    def steady_state(self, f_c: float, m_c: Sequence[float], v_b: Sequence[float] = (0.0, 0.0, 0.0),
                     dt: float = 2.0, max_steps: int = 200, rel_tol: float = 1e-10) -> AllocationResult:
        """Allocation with the slipstream filter settled and J consistent with the speeds: reset, then
        repeat :meth:`allocate` with a long ``dt`` (the exact-ZOH filter settles in one step,
        e^(−ζω·2 s) ≈ 2·10⁻⁸) until the signals stop changing."""
        self.reset()
        res = self.allocate(f_c, m_c, v_b, dt)
        for _ in range(max_steps):
            nxt = self.allocate(f_c, m_c, v_b, dt)
            if all(abs(a - b) <= rel_tol * (1.0 + abs(b)) for a, b in zip(nxt.signals, res.signals)):
                return nxt
            res = nxt
        return res

    # ---------------------------------------------------------------------------------- internals
    def _gamma(self) -> float | None:
        return None

    def _start(self, f_c: float, v_bl: float) -> None:
        """First call after reset: every thruster at an even share of f_c, filters at rest at its slipstream."""
        share = max(f_c, 0.0) / self.slipstreams.n_thrusters
        self._prev_thrust = [share] * len(self.airframe.rotors)
        self._prev_pinned = [False] * len(self.airframe.rotors)
        self.slipstreams.start(v_bl, share)
        self._started = True

    def _advance(self, f_c: float, vx: float, vy: float, vz: float, dt: float) -> OperatingPoint:
        """Step 1 of the module docstring: the operating point of this call."""
        fh = self._f_hat
        if not self._started:
            self._start(f_c, vx * fh[0] + vy * fh[1] + vz * fh[2])
        if self._const_op is not None:
            return self._const_op
        self._v_bl = vx * fh[0] + vy * fh[1] + vz * fh[2]
        if self._j_matters:
            speed = self._speed = math.sqrt(vx * vx + vy * vy + vz * vz)
            j = tuple([self._rotor_j(k, speed) for k in range(len(self.rotor_outputs))])
        else:
            j = self._j_zero
        v_s = self.slipstreams.step(dt) if self._has_surfaces else ()
        return OperatingPoint._make(j, v_s, self._gamma())

    def _rotor_j(self, k: int, speed: float) -> float:
        """J of rotor ``k`` for this step (module docstring): from the previous thrust, or from the
        previous speed when that was a limit."""
        p = self.airframe.propeller
        if self._prev_pinned[k]:
            u = self._prev_sig[self.rotor_outputs[k]]
        else:
            u = speed_for_thrust(p, self._prev_thrust[k], speed)
            u = p.idle_rpm if u < p.idle_rpm else p.max_rpm if u > p.max_rpm else u
        return advance_ratio(speed, u, p.radius_m, p.j_max)

    def _effectiveness_now(self, op: OperatingPoint) -> Matrix:
        return self.effectiveness(op)

    def _solve(self, f_c: float, m: Vec3, op: OperatingPoint
               ) -> tuple[tuple[float, ...], tuple[bool, ...], bool | None]:  # pragma: no cover
        raise NotImplementedError

    def _finish(self, f_c: float, m: Vec3, op: OperatingPoint, x: tuple[float, ...],
                flags: tuple[bool, ...], feasible: bool | None) -> AllocationResult:
        """Step 3 of the module docstring."""
        ach = self._achieved(op, x)
        if self._all_rotors:
            sig = tuple(map(math.sqrt, x))
            idle, k = self._idle_rpm, self._inv_rpm_range
            nrm = tuple([(u - idle) * k for u in sig])
        else:
            sig, nrm = self._signals(x)
        self._prev_sig = sig
        if self._j_matters:  # the thrusts k_t(J) x (for the next step's J) and which rotors sit on a limit
            s, kt0 = self.column_scales(op), self._kt0
            self._prev_thrust = [kt0 * s[i] * x[i] for i in self.rotor_outputs]
            self._prev_pinned = [flags[i] for i in self.rotor_outputs]
        sl = self.slipstreams
        if self._has_surfaces:  # Eq. (61) with the commanded thrust → next filter input
            thr, kt0 = self._prev_thrust, self._kt0
            sl.feed(self._v_bl, [x[i] if r is None else (thr[r] if self._j_matters else kt0 * x[i])
                                 for i, r in zip(sl.source_out, sl.source_rotor)])
        self._op = op
        return AllocationResult._make(self.names, sig, self.units, nrm, f_c, m, ach[0], (ach[1], ach[2], ach[3]),
                                      feasible is False or True in flags, flags, x, feasible)

    def _achieved(self, op: OperatingPoint, x: Sequence[float]) -> list[float]:
        """``B(op) x`` — the wrench the limited variables produce."""
        b = self._effectiveness_now(op)
        if self.n == 4:
            x0, x1, x2, x3 = x
            return [r[0] * x0 + r[1] * x1 + r[2] * x2 + r[3] * x3 for r in b]
        return [sum(map(operator.mul, row, x)) for row in b]

    def _signals(self, x: Sequence[float]) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """Variables → (signals, normalised signals), see the module docstring."""
        sig, nrm = list(x), [0.0] * self.n
        p, fl = self.airframe.propeller, self.airframe.flapper
        for i in self.rotor_outputs:
            u = sig[i] = math.sqrt(x[i])
            nrm[i] = (u - p.idle_rpm) / (p.max_rpm - p.idle_rpm)
        for i in self.surface_outputs:
            nrm[i] = x[i] / self.hi[i]
        if fl is not None:
            i = self.flapper_output
            u = sig[i] = fl.g_inv(x[i])
            nrm[i] = u / fl.max_hz
        return tuple(sig), tuple(nrm)


def _proportional(a: Sequence[float], b: Sequence[float]) -> bool:
    """Is polynomial ``a`` a constant multiple of ``b`` (``b(0) > 0``)?"""
    n = max(len(a), len(b))
    a, b = list(a) + [0.0] * (n - len(a)), list(b) + [0.0] * (n - len(b))
    kappa = a[0] / b[0]
    return all(abs(x - kappa * y) <= 1e-12 * (abs(x) + abs(kappa * y)) + 1e-300 for x, y in zip(a, b))
