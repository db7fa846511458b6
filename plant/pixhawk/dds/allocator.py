"""PX4's control allocator for offboard ``thrust_and_torque``: a normalised ``VehicleThrustSetpoint`` and
``VehicleTorqueSetpoint`` (body FRD) become the motor and servo outputs, as PX4 v1.15+ computes them for the
plant's two airframe kinds, from the autopilot's own figures (:mod:`plant.pixhawk.airframe`, the JSBSim model's
``pixhawk/*`` properties; never the controller's airframe files).

PX4-Autopilot, as stored for this work (checked file by file):

* ``src/modules/control_allocator/ActuatorEffectiveness/ActuatorEffectivenessRotors.cpp``
  (``computeEffectivenessMatrix``): rotor i with position ``p``, unit axis ``a``, thrust coefficient ``ct``
  (CA_ROTORi_CT) and moment ratio ``km`` (CA_ROTORi_KM, > 0 for a rotor whose reaction torque is about ``-a``)
  has the column ``[ct (p × a) − ct km a ; ct a]`` (torque x y z, thrust x y z). Here ``p`` = the rotor's
  ``x-m, y-m`` (z 0), ``a = (0, 0, −1)``, ``ct = k_t · max_rpm²`` (full thrust, N), ``km = yaw_sign · k_q / k_t``
  (``yaw_sign``: the sign of the reaction torque about +z_b, so ``−ct km a = yaw_sign k_q max_rpm² ẑ``).
  Fixed wing (ActuatorEffectivenessFixedWing): one rotor along ``a = (1, 0, 0)`` and control surfaces whose
  column is their torque per unit deflection (CA_SV_CSn_TRQ_R/P/Y): here the surface's moment ``sign`` on its
  axis.
* ``ControlAllocation/ControlAllocationPseudoInverse.cpp``: ``M = pinv(B)``; with ``normalize_rpy`` (the
  multicopter effectiveness sets it) roll and pitch share ``s = max(sqrt(|M_:,0|² / (n_r/2)), same for pitch)``
  (n_r: entries with |·| > 1e-3), yaw ``s = max_i M_i,2``; each thrust axis k ``s = mean |M_i,3+k|`` over its
  non-zero entries (none: the z scale); ``M_n = M diag(1/s)``, entries below 1e-3 set to 0; ``u = M_n c``.
* ``ControlAllocation.cpp`` (clipActuatorSetpoint): motors to [0, 1], servos to [−1, 1].
* ``src/lib/mixer_module/functions/FunctionMotors.hpp`` (``updateValues``): with THR_MDL_FAC = f in (0, 1] the
  relative thrust ``u = f x² + (1 − f) x`` is solved for the output ``x`` (f = 0, PX4's default: ``x = u``).
  It runs on every actuator_motors sample, so it applies to direct ActuatorMotors too
  (:func:`thrust_curve`).

Not PX4's: multicopters default to SequentialDesaturation (CA_METHOD auto), which differs from the clipped
pseudo-inverse only once an output saturates; here the result is clipped, and how much of the wrench could not
be produced is reported (``Allocation.unallocated``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from plant.pixhawk.airframe import PixhawkAirframe

SMALL = 1e-3  # PX4: mix entries below this count as zero
_EPS = float(np.finfo(np.float32).eps)


def thrust_curve(u: float, factor: float) -> float:
    """PX4's FunctionMotors: the output ``x`` whose relative thrust ``f x² + (1 − f) x`` is ``u`` (f = THR_MDL_FAC;
    f outside (0, 1] or |u| at most float32 eps: ``x = u``)."""
    if not _EPS < factor <= 1.0 or -_EPS <= u <= _EPS:
        return u
    b = 1.0 - factor
    t1, t2 = b / (2.0 * factor), b * b / (4.0 * factor * factor)
    if u > 0.0:
        return -t1 + math.sqrt(t2 + u / factor)
    return t1 - math.sqrt(t2 - u / factor)


def effectiveness(af: PixhawkAirframe, n_outputs: int) -> np.ndarray:
    """B (6 × n_outputs) in PX4's units (torque N m and thrust N per unit output; surfaces per unit deflection)."""
    b = np.zeros((6, n_outputs))
    if af.kind == "multicopter":
        ct = af.k_t * af.max_rpm ** 2
        axis = np.array([0.0, 0.0, -1.0])
        for r in af.rotors:
            km = r.yaw_sign * af.k_q / af.k_t
            pos = np.array([r.x_m, r.y_m, 0.0])
            b[:3, r.output] = ct * np.cross(pos, axis) - ct * km * axis
            b[3:, r.output] = ct * axis
    else:
        for i in af.motors:
            b[3, i] = 1.0  # one rotor along +x: its ct cancels in the thrust normalisation
        for s in af.surfaces:
            b[s.axis, s.output] = s.sign
    return b


def _scales(mix: np.ndarray, normalize_rpy: bool) -> np.ndarray:
    """updateControlAllocationMatrixScale (module docstring)."""
    s = np.ones(6)
    if normalize_rpy:
        rp = []
        for col in (0, 1):
            n = int(np.sum(np.abs(mix[:, col]) > SMALL))
            rp.append(math.sqrt(float(mix[:, col] @ mix[:, col]) / (n / 2.0)) if n else 1.0)
        s[0] = s[1] = max(rp)
        s[2] = float(mix[:, 2].max())
    s[5] = 1.0
    for k in (2, 1, 0):  # z first: an axis without actuators takes the z scale
        col = np.abs(mix[:, 3 + k])
        nz = col > _EPS
        s[3 + k] = float(col.sum() / nz.sum()) if nz.any() else s[5]
    return s


@dataclass(frozen=True)
class Allocation:
    """One allocation: ``outputs`` in plant output order (motors 0..1 after the thrust curve, servos −1..1) and the
    part of the normalised wrench the clipped outputs do not produce (``unallocated``, norm)."""

    outputs: list
    unallocated: float


class ControlAllocator:
    """PX4's allocation for one airframe: ``allocate(thrust_xyz, torque_xyz, thr_mdl_fac)``."""

    def __init__(self, af: PixhawkAirframe, output_names):
        names = tuple(output_names)
        self.n = len(names)
        self.motors = [i for i, name in enumerate(names) if name.startswith("Motor")]
        self.effectiveness = effectiveness(af, self.n)
        mix = np.linalg.pinv(self.effectiveness)
        self.scales = _scales(mix, normalize_rpy=af.kind == "multicopter")
        mix = mix / self.scales
        mix[np.abs(mix) < SMALL] = 0.0
        self.mix = mix
        self._b_normalised = self.effectiveness * self.scales[:, None]  # B in normalised units: c = B_n u
        lo = np.full(self.n, -1.0)
        lo[self.motors] = 0.0
        self._lo, self._hi = lo, np.ones(self.n)

    def allocate(self, thrust_xyz, torque_xyz, thr_mdl_fac: float = 0.0) -> Allocation:
        c = np.array([*torque_xyz, *thrust_xyz], dtype=float)
        if not np.all(np.isfinite(c)):  # PX4 passes NaN through to the outputs: every output off
            return Allocation([math.nan] * self.n, math.inf)
        u = np.clip(self.mix @ c, self._lo, self._hi)
        missing = float(np.linalg.norm(self._b_normalised @ u - c * (np.abs(self._b_normalised).sum(1) > 0)))
        out = u.tolist()
        for i in self.motors:
            out[i] = thrust_curve(out[i], thr_mdl_fac)
        return Allocation(out, missing)
