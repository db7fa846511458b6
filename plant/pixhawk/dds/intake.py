"""The DDS face's setpoints in: ``OffboardControlMode``, ``ActuatorMotors``, ``ActuatorServos``,
``VehicleThrustSetpoint``, ``VehicleTorqueSetpoint`` → the commander's offboard signal and the flight stack's
offboard setpoint, as PX4 v1.15+ takes them.

* **Offboard signal** (commander ``HealthAndArmingChecks/checks/offboardCheck.cpp``): an OffboardControlMode
  with any flag set keeps OFFBOARD available while ``now < timestamp + COM_OF_LOSS_T``. Its timestamp is the one
  uxrce_dds_client gives it (``Tools/msg/templates/ucdr/msg.h.em``: 0 → the time of arrival, else
  ``min(timestamp − offset, now)``; the offset is 0 here, the offboard side stamps in the vehicle's clock). PX4
  checks one fresh sample, not a rate: the "stream > 1 s at ≥ 2 Hz" is the user guide's advice, which this
  vehicle does not enforce either. No flag set: no signal (counted).
* **Control level**: the first flag set of the latest OffboardControlMode (:func:`.status.offboard_kind`).
* **direct_actuator** (PX4 ``control_allocator``: ``_publish_controls = flag_control_allocation_enabled``, false
  in OFFBOARD with direct_actuator): ActuatorMotors/ActuatorServos drive the outputs while the vehicle is armed
  and flies OFFBOARD at that level; otherwise PX4's allocator publishes the outputs and the samples are ignored
  (counted by reason). ``control[i]`` is the i-th motor (``MotorN`` of the plant's outputs, N = i + 1),
  ``ActuatorServos.control[j]`` the servo ``ServoN`` (N = j + 1). Each value goes through PX4's FunctionMotors
  (``src/lib/mixer_module/functions/FunctionMotors.hpp``): the THR_MDL_FAC thrust curve, then NaN, or a value
  below −eps on a motor whose ``reversible_flags`` bit is clear, is *off* (PWM_DISARMED); a reversible motor
  maps −1..1 onto the output range. The plant's motors have no stopped state short of disarming, so *off* is
  their lowest output, 0 (idle) — counted. Values above 1 are clamped (the output driver's maximum); a NaN servo
  takes its disarmed value, neutral (0).
* **thrust_and_torque**: VehicleThrustSetpoint is kept; a VehicleTorqueSetpoint runs PX4's allocator on it
  and the latest thrust (ControlAllocator.cpp: "Run allocator on torque changes"),
  :class:`plant.pixhawk.dds.allocator.ControlAllocator`.
* **Lockstep**: every ActuatorMotors sample (every VehicleTorqueSetpoint at the thrust_and_torque level) grants
  one control period, applied or not — as every SET_ACTUATOR_CONTROL_TARGET does over MAVLink.
* On entering OFFBOARD the outputs hold what the vehicle flew last (PX4's output module keeps the allocator's
  last actuator_motors until the first offboard sample).
"""

from __future__ import annotations

import math

from plant.pixhawk.dds.allocator import ControlAllocator, thrust_curve
from plant.pixhawk.dds.status import offboard_kind

_EPS = 1.1920929e-07  # FLT_EPSILON


def _slots(output_names, prefix: str) -> list[tuple[int, int]]:
    """(plant output index, message slot) of the outputs named ``<prefix>N`` (slot N - 1)."""
    out = []
    for i, name in enumerate(output_names):
        if name.startswith(prefix) and name[len(prefix):].isdigit():
            out.append((i, int(name[len(prefix):]) - 1))
    return out


class DdsIntake:
    """``commander`` (offboard signal, arming, flown mode), ``flight`` (clock, setpoint, outputs), ``params``
    (THR_MDL_FAC), ``stats``; ``on_level_change()``: the offboard control level changed (VehicleControlMode)."""

    def __init__(self, *, airframe, output_names, commander, flight, params, stats, on_level_change):
        names = tuple(output_names)
        self._commander, self._flight, self._params, self._stats = commander, flight, params, stats
        self._on_level_change = on_level_change
        self._motors, self._servos = _slots(names, "Motor"), _slots(names, "Servo")
        self._values = [0.0] * len(names)
        self._allocator = ControlAllocator(airframe, names)
        self._thrust = (0.0, 0.0, 0.0)
        self.kind: str | None = None  # the latest OffboardControlMode's control level

    # ------------------------------------------------------------ offboard
    def offboard_mode(self, ocm) -> None:
        self._stats.offboard_modes += 1
        kind = offboard_kind(ocm)
        if kind is None:
            self._stats.offboard_modes_no_flag += 1
            return
        if kind not in ("direct_actuator", "thrust_and_torque"):
            self._stats.offboard_unsupported_flag += 1
        now = self._flight.now_us
        ts = int(ocm.timestamp)
        self._commander.offboard_signal(now if ts == 0 else min(ts, now))
        if kind != self.kind:
            self.kind = kind
            self._on_level_change()

    def entered_offboard(self) -> None:
        """The vehicle flies OFFBOARD (again): hold its last outputs until an offboard sample arrives."""
        self._values = list(self._flight.outputs)
        self._flight.set_offboard_setpoint(list(self._values))

    def _flying(self, level: str) -> str | None:
        """None if samples of ``level`` drive the outputs now, else why not."""
        c = self._commander
        if not c.armed:
            return "disarmed"
        if c.mode != "OFFBOARD":
            return "not_offboard"
        return None if self.kind == level else "allocation"

    # ------------------------------------------------------ direct actuator
    def motors(self, s) -> bool:
        """One ActuatorMotors; True if it grants a lockstep period."""
        st = self._stats
        st.motors += 1
        why = self._flying("direct_actuator")
        if why is None:
            self._take_motors(s.control, int(s.reversible_flags))
            self._flight.set_offboard_setpoint(list(self._values))
            st.motors_applied += 1
        elif why == "disarmed":
            st.motors_ignored_disarmed += 1
        elif why == "not_offboard":
            st.motors_ignored_not_offboard += 1
        else:
            st.motors_ignored_allocation += 1
        return self.kind != "thrust_and_torque"

    def _take_motors(self, control, reversible: int) -> None:
        st, factor, values = self._stats, self._params["THR_MDL_FAC"], self._values
        for i, slot in self._motors:
            v = float(control[slot])
            rev = bool(reversible >> slot & 1)
            if rev:
                st.motors_reversible_flagged += 1
            if v == v:
                v = thrust_curve(v, factor)
            if v != v or (v < -_EPS and not rev):
                values[i] = 0.0  # off: the plant's lowest motor output
                st.motor_values_off += 1
                continue
            if rev:
                v = (v + 1.0) * 0.5  # -1..1 spans the output range
            if v > 1.0:
                v = 1.0
                st.motor_values_clamped += 1
            values[i] = v if v > 0.0 else 0.0

    def servos(self, s) -> None:
        st = self._stats
        st.servos += 1
        if self._flying("direct_actuator") is not None:
            st.servos_ignored += 1
            return
        values = self._values
        for i, slot in self._servos:
            v = float(s.control[slot]) if slot < len(s.control) else math.nan
            if v != v:
                v = 0.0
                st.servo_values_off += 1
            elif not -1.0 <= v <= 1.0:
                v = -1.0 if v < -1.0 else 1.0
                st.servo_values_clamped += 1
            values[i] = v
        self._flight.set_offboard_setpoint(list(values))
        st.servos_applied += 1

    # --------------------------------------------------- thrust and torque
    def thrust(self, s) -> None:
        self._stats.thrust_setpoints += 1
        self._thrust = (float(s.xyz[0]), float(s.xyz[1]), float(s.xyz[2]))

    def torque(self, s) -> bool:
        """One VehicleTorqueSetpoint; True if it grants a lockstep period."""
        st = self._stats
        st.torque_setpoints += 1
        if self._flying("thrust_and_torque") is not None:
            st.wrench_ignored += 1
        else:
            a = self._allocator.allocate(self._thrust, [float(x) for x in s.xyz], self._params["THR_MDL_FAC"])
            if a.unallocated == math.inf:
                st.wrench_nonfinite += 1
                self._values = [0.0] * len(self._values)  # motors off (idle), servos at their disarmed value
            else:
                if a.unallocated > 1e-6:
                    st.wrench_saturated += 1
                self._values = a.outputs
            self._flight.set_offboard_setpoint(list(self._values))
            st.wrench_applied += 1
        return self.kind == "thrust_and_torque"
