"""Actuator models of Sect. 4.1: propeller (Eq. 58–59), control surface with slipstream (Eq. 60–61)
and its second-order low-pass filter, flapping surface (Eq. 62).

Pure functions on floats plus one tiny stateful filter; no I/O. Units: propeller speed in RPM,
deflections in degrees, flapping frequency in Hz, forces in N, speeds in m/s.
"""

from __future__ import annotations

import math

from ..airframe import RHO_SEA_LEVEL_KG_M3, Propeller

SLIPSTREAM_FILTER_HZ = 2.0  # Sect. 4.1.2: 2 Hz natural frequency
SLIPSTREAM_FILTER_ZETA = 0.707  # Sect. 4.1.2: damping ratio


# --------------------------------------------------------------------------------------------
# propeller, Eq. (58)–(59)


def advance_ratio(speed_m_s: float, prev_rpm: float, radius_m: float, j_max: float) -> float:
    """Eq. (59): ``J = ||v_b|| / (2R · u_prev/60)``, bounded to ``[0, j_max]`` (Sect. 4.1.1).

    ``prev_rpm`` is the propeller speed of the previous step. A stopped propeller (``prev_rpm <= 0``)
    in moving air is at the bound ``j_max``; at rest, ``J = 0``.
    """
    if speed_m_s <= 0.0:
        return 0.0
    rev_s = prev_rpm / 60.0
    if rev_s <= 0.0:
        return j_max
    j = speed_m_s / (2.0 * radius_m * rev_s)
    return j if j < j_max else j_max


def propeller_thrust(prop: Propeller, rpm: float, j: float = 0.0) -> float:
    """Eq. (58a): magnitude ``k_t(J) u²`` of the thrust along f̂_b (N)."""
    return prop.k_t(j) * rpm * rpm


def speed_for_thrust(prop: Propeller, thrust_n: float, speed_m_s: float) -> float:
    """The propeller speed (RPM) whose thrust at its *own* advance ratio is ``thrust_n``: Eq. (58a) and
    Eq. (59) solved together, ``k_t(J(u)) u² = T`` with ``J(u) = ||v_b|| / (2R u/60)`` bounded by j_max.

    With ``a = 60 ||v_b|| / (2R)`` (so ``J = a/u``) and ``k_t(J) = Σ c_n Jⁿ`` the thrust is
    ``Σ c_n aⁿ u^(2−n)``: for Table 1's quadratic a quadratic in ``u``, solved in closed form (other
    degrees: bisection). Below ``u = a/j_max`` the bound holds J at j_max and ``T = k_t(j_max) u²``. The
    thrust rises monotonically with ``u`` when ``k_t > 0`` and ``2k_t − J k_t' > 0`` on ``[0, j_max]``
    (:func:`thrust_is_monotone`), so the answer is unique. ``thrust_n <= 0`` gives 0.
    """
    if thrust_n <= 0.0:
        return 0.0
    c = prop.k_t_poly
    if speed_m_s <= 0.0 or len(c) == 1:
        return math.sqrt(thrust_n / c[0])
    a = 30.0 * speed_m_s / prop.radius_m
    u_b = a / prop.j_max
    kt_b = prop.k_t(prop.j_max)
    if thrust_n <= kt_b * u_b * u_b:
        return math.sqrt(thrust_n / kt_b)
    if len(c) <= 3:
        c1 = c[1] * a
        c2 = (c[2] * a * a if len(c) == 3 else 0.0) - thrust_n
        disc = c1 * c1 - 4.0 * c[0] * c2
        if disc >= 0.0:  # the positive root, written without cancellation
            r = math.sqrt(disc)
            return (r - c1) / (2.0 * c[0]) if c1 <= 0.0 else -2.0 * c2 / (c1 + r)
    lo, hi = u_b, 2.0 * u_b
    while prop.k_t(a / hi) * hi * hi < thrust_n:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if prop.k_t(a / mid) * mid * mid < thrust_n:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def thrust_is_monotone(prop: Propeller, samples: int = 201) -> bool:
    """Does the thrust ``k_t(J(u)) u²`` rise with ``u`` at every airspeed? True when ``k_t(J) > 0`` and
    ``d/du = u (2 k_t − J k_t')`` > 0 for J in ``[0, j_max]`` (checked on a grid)."""
    c = prop.k_t_poly
    for i in range(samples):
        j = prop.j_max * i / (samples - 1)
        kt = prop.k_t(j)
        dkt = sum(n * c[n] * j ** (n - 1) for n in range(1, len(c)))
        if not (kt > 0.0 and 2.0 * kt - j * dkt > 0.0):
            return False
    return True


# --------------------------------------------------------------------------------------------
# control surface slipstream, Eq. (60)–(61)


def slipstream_speed(v_longitudinal_m_s: float, thrust_n: float, disk_area_m2: float,
                     rho: float = RHO_SEA_LEVEL_KG_M3) -> float:
    """Eq. (61), momentum theory: ``v_s = sqrt(v_bl² + 2||u_k^f|| / (ρ π R²))``.

    ``thrust_n`` is the commanded thrust of the rotor (or flapping wing) washing the surface; a
    negative value (never commanded) counts as zero.
    """
    t = thrust_n if thrust_n > 0.0 else 0.0
    return math.sqrt(v_longitudinal_m_s * v_longitudinal_m_s + 2.0 * t / (rho * disk_area_m2))


def hover_slipstream_floor(mass_kg: float, n_thrusters: int, disk_area_m2: float,
                           g: float, rho: float = RHO_SEA_LEVEL_KG_M3) -> float:
    """The lower bound of Sect. 4.1.2: Eq. (61) with ``v_bl = 0`` and ``||u_k^f|| = m g / n_thrusters``."""
    return slipstream_speed(0.0, mass_kg * g / n_thrusters, disk_area_m2, rho)


class SecondOrderLowPass:
    """``ÿ + 2ζω ẏ + ω² y = ω² u`` — the slipstream filter of Sect. 4.1.2 (2 Hz, ζ = 0.707 by default).

    Discretisation: **exact zero-order hold**, recomputed for the actual ``dt`` of every call. Over
    one step the input is held at the value given for that step, so the state moves exactly as the
    continuous system would:  ``[e, ẏ](t+dt) = exp(A dt) [e, ẏ](t)`` with ``e = y − u``. The transition
    matrix is written in closed form (under-, critically or over-damped), so the filter is exact and
    stable (``|eig| = exp(−ζω dt) < 1``) for any ``dt > 0`` and has unit DC gain. The coefficients
    are cached for a repeated ``dt``.
    """

    __slots__ = ("wn", "zeta", "y", "ydot", "_dt", "_p11", "_p12", "_p21", "_p22")

    def __init__(self, freq_hz: float = SLIPSTREAM_FILTER_HZ, zeta: float = SLIPSTREAM_FILTER_ZETA,
                 value: float = 0.0):
        if not (freq_hz > 0.0 and zeta > 0.0 and math.isfinite(freq_hz) and math.isfinite(zeta)):
            raise ValueError(f"filter needs a positive frequency and damping, got {freq_hz!r}, {zeta!r}")
        self.wn = 2.0 * math.pi * freq_hz
        self.zeta = zeta
        self._dt = -1.0
        self._p11 = self._p12 = self._p21 = self._p22 = 0.0
        self.reset(value)

    def reset(self, value: float) -> None:
        """Put the filter at rest at ``value`` (output ``value``, zero rate)."""
        self.y = float(value)
        self.ydot = 0.0

    def _coefficients(self, dt: float) -> None:
        wn, z = self.wn, self.zeta
        sigma = z * wn
        if z < 1.0:
            wd = wn * math.sqrt(1.0 - z * z)
            c, s_over = math.cos(wd * dt), math.sin(wd * dt) / wd
        elif z > 1.0:
            wd = wn * math.sqrt(z * z - 1.0)
            c, s_over = math.cosh(wd * dt), math.sinh(wd * dt) / wd
        else:
            c, s_over = 1.0, dt
        decay = math.exp(-sigma * dt)
        self._p11 = decay * (c + sigma * s_over)
        self._p12 = decay * s_over
        self._p21 = -decay * wn * wn * s_over
        self._p22 = decay * (c - sigma * s_over)
        self._dt = dt

    def step(self, u: float, dt: float) -> float:
        """Advance by ``dt`` seconds with the input held at ``u``; return the new output."""
        if dt != self._dt:
            self._coefficients(dt)
        e = self.y - u
        v = self.ydot
        self.y = u + self._p11 * e + self._p12 * v
        self.ydot = self._p21 * e + self._p22 * v
        return self.y


def step_response(t: float, freq_hz: float = SLIPSTREAM_FILTER_HZ,
                  zeta: float = SLIPSTREAM_FILTER_ZETA) -> float:
    """Analytic unit-step response of the continuous filter (from rest at 0), for ζ < 1."""
    wn = 2.0 * math.pi * freq_hz
    sigma, wd = zeta * wn, wn * math.sqrt(1.0 - zeta * zeta)
    return 1.0 - math.exp(-sigma * t) * (math.cos(wd * t) + sigma / wd * math.sin(wd * t))
