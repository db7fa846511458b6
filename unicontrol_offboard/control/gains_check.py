"""Gain conditions of the stability analysis, Sect. 3.4.

* Eq. (42)–(46) and (51)–(54): 4 K_pp m / K_pd² ≥ f_c,max (position error dynamics stable for every
  admissible f^c ∈ [0, f_c,max]).
* Sect. 3.4.4: K_v² / (4m) ≤ K_hp (height error dynamics not oscillatory-unstable in hover).
* Sect. 3.4.1: K_ap > 0 and K_ap⁻¹ K_ad > 0 (Lyapunov function Eq. 25 positive definite, Eq. 30
  negative semi-definite) — checked as positive definiteness of the symmetric part.

``closed_loop_eigenvalues`` evaluates the A matrices of Eq. (42) (agile fixed-wing level flight) and
Eq. (51) (hover, also the quadrotor of Sect. 3.4.5) at f^c = f_c,max.

Note: the position condition is the paper's (it keeps the square root of Eq. 45/53 imaginary, i.e. the
position modes at most critically damped for every f^c ≤ f_c,max). It is sufficient, not necessary:
when it fails the eigenvalues printed beside it show whether the modes are merely over-damped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..airframe import Airframe, Gains

_REL_TOL = 1e-9  # the Table 3 fixed-wing gains meet K_v²/(4m) ≤ K_hp with equality


@dataclass(frozen=True)
class Condition:
    name: str
    expression: str
    value: float
    limit: float
    holds: bool


def _pd(m: np.ndarray) -> tuple[bool, float]:
    sym = 0.5 * (m + m.T)
    lam = float(np.linalg.eigvalsh(sym).min())
    return lam > 0.0, lam


def check_conditions(airframe: Airframe, gains: Gains | None = None) -> list[Condition]:
    g = gains or airframe.gains
    m, fc_max = airframe.mass_kg, airframe.fc_max_n
    out: list[Condition] = []
    lhs = float("inf") if g.K_pd == 0.0 else 4.0 * g.K_pp * m / g.K_pd ** 2
    out.append(Condition("position", "4*K_pp*m/K_pd^2 >= f_c,max", lhs, fc_max,
                         lhs >= fc_max * (1.0 - _REL_TOL)))
    lhs = g.K_v ** 2 / (4.0 * m)
    out.append(Condition("height", "K_v^2/(4m) <= K_hp", lhs, g.K_hp, lhs <= g.K_hp * (1.0 + _REL_TOL)))
    kap, kad = np.array(g.K_ap), np.array(g.K_ad)
    ok, lam = _pd(kap)
    out.append(Condition("attitude_p", "K_ap > 0 (min eigenvalue)", lam, 0.0, ok))
    if ok and abs(np.linalg.det(kap)) > 0.0:
        ok2, lam2 = _pd(np.linalg.solve(kap, kad))
    else:
        ok2, lam2 = False, float("nan")
    out.append(Condition("attitude_d", "K_ap^-1 K_ad > 0 (min eigenvalue)", lam2, 0.0, ok2))
    return out


def closed_loop_matrices(airframe: Airframe, gains: Gains | None = None, f_c: float | None = None):
    """(A of Eq. 42, A of Eq. 51) at f^c (default f_c,max), states [Δp_i, Δv_i]."""
    g = gains or airframe.gains
    m = airframe.mass_kg
    fc = airframe.fc_max_n if f_c is None else f_c
    kp, kd = g.K_pp * fc / m, g.K_pd * fc / m
    a42 = np.zeros((6, 6))
    a42[0:3, 3:6] = np.eye(3)
    a42[3, 3] = -g.K_v / m
    a42[4, 1], a42[4, 4] = -kp, -kd
    a42[5, 2], a42[5, 5] = -kp, -kd
    a51 = np.zeros((6, 6))
    a51[0:3, 3:6] = np.eye(3)
    a51[3, 0], a51[3, 3] = -kp, -kd
    a51[4, 1], a51[4, 4] = -kp, -kd
    a51[5, 2], a51[5, 5] = -g.K_hp / m, -g.K_v / m
    return a42, a51


def closed_loop_eigenvalues(airframe: Airframe, gains: Gains | None = None, f_c: float | None = None):
    a42, a51 = closed_loop_matrices(airframe, gains, f_c)
    key = lambda z: (round(z.real, 9), round(z.imag, 9))  # noqa: E731
    return sorted(np.linalg.eigvals(a42), key=key), sorted(np.linalg.eigvals(a51), key=key)
