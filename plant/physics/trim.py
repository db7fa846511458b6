"""Level-flight trim of the agile fixed-wing on the JSBSim model itself.

Unknowns: angle of attack alpha (= pitch, level flight path), sideslip beta, and the four
normalised outputs (throttle, aileron, elevator, rudder); residuals: the six body accelerations
(udot, vdot, wdot, pdot, qdot, rdot) at the trim state with wings level. The propeller torque
and slipstream make the trim asymmetric (aileron against the torque, rudder/sideslip against
the swirl-free but torque-rolled aircraft). Solved by Newton's method with finite differences
(each evaluation = JSBSim run_ic with the actuator states set to their commands, no integration).

Used by ``Plant`` for ``initial="air:ALT:SPEED"`` of the fixed-wing and by the tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

FT = 0.3048
MIN_TRIM_SPEED_M_S = 3.0


@dataclass(frozen=True)
class TrimResult:
    speed_m_s: float
    alpha_rad: float
    beta_rad: float
    controls: tuple[float, float, float, float]   # Motor1, Servo1 (ail), Servo2 (elev), Servo3 (rud)
    residual: float                               # max |acceleration residual| (SI)
    rpm: float
    thrust_n: float

    @property
    def pitch_rad(self) -> float:
        return self.alpha_rad


def _residual(plant, speed: float, x: np.ndarray) -> np.ndarray:
    fdm = plant.fdm
    a, b = float(x[0]), float(x[1])
    fdm["ic/theta-rad"] = a
    fdm["ic/phi-rad"] = 0.0
    fdm["ic/psi-true-rad"] = 0.0
    for p in ("ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec"):
        fdm[p] = 0.0
    fdm["ic/u-fps"] = speed * math.cos(a) * math.cos(b) / FT
    fdm["ic/v-fps"] = speed * math.sin(b) / FT
    fdm["ic/w-fps"] = speed * math.sin(a) * math.cos(b) / FT
    plant.set_actuators([float(v) for v in x[2:]], armed=True, prime=True)  # the actuator states at the commands
    return np.array([fdm["accelerations/udot-ft_sec2"] * FT, fdm["accelerations/vdot-ft_sec2"] * FT,
                     fdm["accelerations/wdot-ft_sec2"] * FT, fdm["accelerations/pdot-rad_sec2"],
                     fdm["accelerations/qdot-rad_sec2"], fdm["accelerations/rdot-rad_sec2"]])


def trim_level(plant, speed_m_s: float, iterations: int = 25, tol: float = 1e-6) -> TrimResult | None:
    """Trim ``plant`` (agile_fixed_wing) in level wings-level flight at ``speed_m_s``.

    Leaves the FDM at the trim state with actuators primed; returns None if the Newton
    iteration does not converge or a control leaves its range."""
    x = np.array([math.radians(10.0), 0.0, 0.4, 0.0, -0.1, 0.0])
    lo = np.array([-0.5, -0.5, 0.0, -1.0, -1.0, -1.0])
    hi = np.array([1.2, 0.5, 1.0, 1.0, 1.0, 1.0])
    bad0 = plant.bad_actuator_values
    r = _residual(plant, speed_m_s, x)
    for _ in range(iterations):
        if np.max(np.abs(r)) < tol:
            break
        jac = np.empty((6, 6))
        for j in range(6):
            h = 1e-5
            xp = x.copy()
            xp[j] += h
            jac[:, j] = (_residual(plant, speed_m_s, xp) - r) / h
        try:
            dx = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            return None
        step = 1.0
        while step > 1e-3:  # backtracking keeps the iterate inside the control ranges
            xn = np.clip(x + step * dx, lo, hi)
            rn = _residual(plant, speed_m_s, xn)
            if np.max(np.abs(rn)) < np.max(np.abs(r)):
                break
            step *= 0.5
        x, r = xn, rn
    r = _residual(plant, speed_m_s, x)
    plant.bad_actuator_values = bad0
    if not np.max(np.abs(r)) < 1e-3:
        return None
    fdm = plant.fdm
    return TrimResult(speed_m_s, float(x[0]), float(x[1]), tuple(float(v) for v in x[2:]),
                      float(np.max(np.abs(r))), fdm["propulsion/prop/rpm"], fdm["propulsion/prop/thrust-N"])


def initial_trim(plant, speed_m_s: float, alt_agl_m: float) -> TrimResult | None:
    """Trim for an air start ``alt_agl_m`` above home; None below MIN_TRIM_SPEED_M_S (the plant then starts
    hanging nose-up on its propeller, pitch 90 deg)."""
    if speed_m_s < MIN_TRIM_SPEED_M_S:
        return None
    fdm = plant.fdm
    fdm["ic/lat-geod-deg"] = plant.cfg.home_lat_deg
    fdm["ic/long-gc-deg"] = plant.cfg.home_lon_deg
    fdm["ic/terrain-elevation-ft"] = plant.cfg.home_alt_m / FT
    fdm["ic/h-agl-ft"] = alt_agl_m / FT
    return trim_level(plant, speed_m_s)
