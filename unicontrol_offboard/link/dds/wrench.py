"""Our force and moment in PX4's normalised units: ``VehicleThrustSetpoint`` / ``VehicleTorqueSetpoint``.

What PX4 does with them (PX4-Autopilot, src/modules/control_allocator/, v1.15/v1.16 and main):

* **Effectiveness** (``ActuatorEffectiveness/ActuatorEffectivenessRotors.cpp``,
  ``computeEffectivenessMatrix``): for rotor i with position ``p_i`` (``CA_ROTORi_PX/PY/PZ``), unit axis
  ``a_i`` (``CA_ROTORi_AX/AY/AZ``, multicopter: ``[0, 0, −1]``), thrust coefficient ``ct_i`` (``CA_ROTORi_CT``)
  and moment ratio ``km_i`` (``CA_ROTORi_KM``, > 0 for a CCW rotor) the column of the 6×n matrix B is
  ``[ct_i (p_i × a_i) − ct_i km_i a_i ;  ct_i a_i]`` (rows: torque x, y, z, then thrust x, y, z). The
  allocator's output ``α_i`` is the motor's *relative thrust* (0…1): thrust ``ct_i α_i``.
* **Mix** (``ControlAllocation/ControlAllocationPseudoInverse.cpp``): ``M = pinv(B)`` (``matrix::geninv``),
  then per axis a scale s (``updateControlAllocationMatrixScale``, multicopters have ``normalize_rpy``):
  ``s_r = sqrt(‖M[:,0]‖² / (n_r/2))``, ``s_p`` likewise from column 1 (n_r, n_p: entries with |·| > 1e-3),
  ``s_roll = s_pitch = max(s_r, s_p)``; ``s_yaw = max_i M[i,2]``; thrust axis k: ``s_k = mean |M[i,3+k]|`` over
  the non-zero entries (none: the z scale). PRs #18368 (normalisation, made equal to the old mixer files')
  and #18984 (divide by the contributing actuators only). Then ``M_n = M diag(1/s)`` and
  ``α = M_n c`` for the setpoint ``c = [τ_x, τ_y, τ_z, T_x, T_y, T_z]`` (``allocate``; trims 0 on a
  multicopter; SequentialDesaturation only changes α when it saturates).

So ``c = diag(s) · B · α`` for any α the rotors can produce (``B M = I`` on the controlled axes). With
``ct_i`` in newtons, ``B α`` is the physical wrench, hence **our normalisation** (Eq. 63's ``f^c``, ``m^c``):

    c_torque = (s_roll m_x, s_pitch m_y, s_yaw m_z),      c_thrust = s_T ∘ (f^c f̂_b)

with B built from the airframe file: ``p_i`` = rotor position, ``a_i = f̂_b``, ``ct_i = k_t(0) u_max²``
(the rotor's full thrust, Table 2's thrust:weight), ``km_i = −spin_i k_q(0)/k_t(0)`` (our reaction torque
``spin_i k_q u² f̂_b`` equals PX4's ``−ct km a``). For the paper's quadrotor this gives
``T_z = −f^c / (4 ct)`` and the torques over the mean arm (a unit wrench per axis, as PX4's rate controller
expects). The PX4 parameters that make the vehicle's B this one are :func:`px4_rotor_parameters`. PX4 then
turns α into an output with its thrust curve ``THR_MDL_FAC`` (FunctionMotors.hpp: relative thrust
``= f x² + (1 − f) x``): our motors' thrust ∝ rpm², rpm linear in the output from idle to max
(``motor_normalization = linear_in_speed``), i.e. ``α = (r + (1 − r) x)²`` with ``r = idle/max`` — PX4's
curve matches that only for r = 0 (f = 1); for the quadrotor (r = 0.29) the best f is ≈ 0.29 and the idle
thrust r² ≈ 9 % is not modelled. Direct actuators (``ActuatorMotors``) pass through the same curve: set
``THR_MDL_FAC = 0`` for them so that our output values reach the ESCs unchanged.

Only airframes whose outputs are all rotors along f̂_b (the quadrotor) can use PX4's allocator this way;
PX4 scales control surfaces by ``CA_SV_CSn_TRQ_*`` and airspeed (ActuatorEffectivenessControlSurfaces), which
no airframe file defines: :class:`WrenchNormalisation` refuses them.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ...airframe import Airframe
from ...allocation import make_allocator

SMALL = 1e-3  # PX4's threshold for a non-zero mix entry (ControlAllocationPseudoInverse.cpp)


class WrenchOutputError(ValueError):
    """This airframe cannot fly through PX4's allocator (names the file and why)."""


def _rotors_along_force_axis(airframe: Airframe) -> None:
    af = airframe
    if af.propeller is None or len(af.rotors) != len(af.outputs) or af.surfaces or af.tilt_deg is not None:
        raise WrenchOutputError(
            f"{af.source_path}: --output wrench needs an airframe whose outputs are all rotors along f̂_b "
            f"(a multicopter); the {af.name!r} has {len(af.rotors)} rotors and {len(af.surfaces)} surfaces"
            f"{', a tilting wing' if af.tilt_deg is not None else ''}: PX4 scales surfaces by its "
            "CA_SV_CSn_TRQ_* parameters, which the airframe file does not define. Use --output actuators")


def px4_rotor_parameters(airframe: Airframe) -> list[dict[str, float]]:
    """``CA_ROTORi_*`` values (i = 0…) that give PX4 this airframe's effectiveness, in PX4's units."""
    _rotors_along_force_axis(airframe)
    p = airframe.propeller
    ct = p.k_t(0.0) * p.max_rpm ** 2
    km = p.k_q(0.0) / p.k_t(0.0)
    ax = airframe.force_axis_b
    by_name = {r.name: r for r in airframe.rotors}
    rows = []
    for name in airframe.outputs:  # output order: rotor i of PX4 is Motor(i+1)
        r = by_name[name]
        rows.append({"PX": r.position_m[0], "PY": r.position_m[1], "PZ": r.position_m[2],
                     "AX": ax[0], "AY": ax[1], "AZ": ax[2], "CT": ct, "KM": -r.spin * km})
    return rows


def px4_effectiveness(rotors: Sequence[dict[str, float]]) -> np.ndarray:
    """B (6×n) from ``CA_ROTORi_*`` values as ActuatorEffectivenessRotors builds it."""
    cols = []
    for r in rotors:
        axis = np.array([r["AX"], r["AY"], r["AZ"]], dtype=float)
        axis /= np.linalg.norm(axis)
        pos = np.array([r["PX"], r["PY"], r["PZ"]], dtype=float)
        ct, km = r["CT"], r["KM"]
        cols.append(np.concatenate([ct * np.cross(pos, axis) - ct * km * axis, ct * axis]))
    return np.array(cols, dtype=float).T


def px4_scales(mix: np.ndarray) -> np.ndarray:
    """The six per-axis scales of updateControlAllocationMatrixScale (normalize_rpy = true)."""
    s = np.ones(6)
    rp = []
    for col in (0, 1):
        n_nonzero = int(np.sum(np.abs(mix[:, col]) > SMALL))
        rp.append(math.sqrt(float(mix[:, col] @ mix[:, col]) / (n_nonzero / 2.0)) if n_nonzero else 1.0)
    s[0] = s[1] = max(rp)
    s[2] = float(mix[:, 2].max())
    s[5] = 1.0
    for k in (2, 1, 0):  # z first: x and y fall back to it
        col = np.abs(mix[:, 3 + k])
        nz = col > np.finfo(np.float32).eps
        s[3 + k] = float(col.sum() / nz.sum()) if nz.any() else s[5]
    return s


class WrenchNormalisation:
    """Our (f^c, m^c) → PX4's normalised (thrust xyz, torque xyz) for one airframe (module docstring)."""

    def __init__(self, airframe: Airframe):
        _rotors_along_force_axis(airframe)
        self.airframe = airframe
        self.rotor_parameters = px4_rotor_parameters(airframe)
        b = px4_effectiveness(self.rotor_parameters)
        self.scales = px4_scales(np.linalg.pinv(b))
        self._f_hat = airframe.force_axis_b
        alloc = make_allocator(airframe)
        self._b_ours = alloc.effectiveness_matrix(alloc.hover_operating_point())  # Eq. (63), 4×n in u²
        p = airframe.propeller
        self._idle, self._span = p.idle_rpm, p.max_rpm - p.idle_rpm

    def normalise(self, f_c: float, m_c: Sequence[float]) -> tuple[list[float], list[float]]:
        """(VehicleThrustSetpoint.xyz, VehicleTorqueSetpoint.xyz) for force f_c (N along f̂_b), m_c (N·m, FRD)."""
        s, f = self.scales, self._f_hat
        thrust = [s[3] * f_c * f[0], s[4] * f_c * f[1], s[5] * f_c * f[2]]
        torque = [s[0] * m_c[0], s[1] * m_c[1], s[2] * m_c[2]]
        return thrust, torque

    def wrench_of_controls(self, controls: Sequence[float]) -> tuple[float, tuple[float, float, float]]:
        """The wrench our normalised motor signals produce (B of the allocation module, Eq. 63)."""
        x = np.array([(self._idle + u * self._span) ** 2 for u in controls])
        w = self._b_ours @ x
        return float(w[0]), (float(w[1]), float(w[2]), float(w[3]))


def collective_thrust(airframe: Airframe):
    """A function: normalised motor signals (output order) → PX4's normalised collective thrust xyz, for the
    land detector under direct_actuator (it reads ``−VehicleThrustSetpoint.xyz[2]`` against MPC_THR_HOVER).

    Thrust of rotor j is ``k_t(0) u_j²`` (Eq. 58a), of a flapper ``g(f)`` (Eq. 62), along f̂_b; normalised as
    PX4's thrust scale does for rotors along one axis: by the sum of their full thrusts (``s_T = 1/(n ct)``)."""
    af, p, fl = airframe, airframe.propeller, airframe.flapper
    idx = {name: i for i, name in enumerate(af.outputs)}
    f_hat = af.force_axis_b
    if p is not None:
        outs = [idx[r.name] for r in af.rotors]
        full = len(outs) * p.k_t(0.0) * p.max_rpm ** 2
        idle, span, kt = p.idle_rpm, p.max_rpm - p.idle_rpm, p.k_t(0.0)

        def thrust_of(u):
            return sum(kt * (idle + u[i] * span) ** 2 for i in outs)
    else:
        out, full = idx[fl.name], fl.g(fl.max_hz)

        def thrust_of(u):
            return fl.g(u[out] * fl.max_hz)

    def collective(controls: Sequence[float]) -> list[float]:
        t = thrust_of(controls) / full
        return [t * f_hat[0], t * f_hat[1], t * f_hat[2]]

    return collective
