"""The DDS link's setpoints: ``OffboardControlMode`` + ``ActuatorMotors``/``ActuatorServos`` (direct_actuator),
or + ``VehicleThrustSetpoint``/``VehicleTorqueSetpoint`` (thrust_and_torque, PX4's own allocator); the
control clock; the held setpoint and its ≥ 2 Hz offboard heartbeat.

* **One flag** in OffboardControlMode (the one in use): PX4 takes the first flag set in the order
  position … direct_actuator (commander ``control_mode.cpp``), and offboardCheck.cpp accepts any flag set,
  fresh within COM_OF_LOSS_T. It goes out with every setpoint, and at 2.5 Hz on its own while a setpoint is
  held more slowly (the lockstep runner holds at 2.5 Hz), never without a setpoint held or sent (obligation
  8: the stream stops when the runner stops).
* **Control clock** (DDS-CONTRACT 2): ``timestamp`` = the first answered state's time + k · control period;
  ``timestamp_sample`` = the time of the state answered. Repeated sends carry the same stamps.
* **Land-detector hazard** (PX4 issue #26839, fixed by PR #26854 in main; v1.15 … v1.17 affected): under
  direct_actuator nothing in PX4 publishes ``vehicle_thrust_setpoint``, so the multicopter land detector
  reads a stale zero thrust (``-xyz[2]`` against MPC_THR_MIN/MPC_THR_HOVER) and can declare "landed" in
  the air, then auto-disarm after COM_DISARM_LAND. With ``land_detector_thrust`` (the default) every
  direct setpoint is followed by a VehicleThrustSetpoint carrying the collective thrust of the motors
  (:func:`.wrench.collective_thrust`). PX4's allocator ignores it while allocation is off
  (ControlAllocator: ``_publish_controls = flag_control_allocation_enabled``).
* **Wrench**: thrust first, torque second — PX4's allocator runs on a torque update
  (ControlAllocator::Run, "Run allocator on torque changes") and must see this step's thrust.
"""

from __future__ import annotations

import math
import time
from typing import Sequence

from .outputs import OutputMap
from .wrench import WrenchNormalisation, collective_thrust

OCM_HEARTBEAT_S = 0.4  # while a setpoint is held: OffboardControlMode at least every 0.4 s (> 2 Hz)
OUTPUTS = ("actuators", "wrench")


class SetpointOutput:
    """Owns the control clock, the held setpoint, when OffboardControlMode was last sent, the output kind."""

    def __init__(self, core, states, airframe, *, output: str = "actuators", control_rate_hz: float | None = None,
                 safe_controls: Sequence[float] | None = None, land_detector_thrust: bool = True):
        if output not in OUTPUTS:
            raise ValueError(f"output {output!r}: one of {', '.join(OUTPUTS)}")
        ms = core.url.message_set
        self._core, self._stats, self._states = core, core.stats, states
        self.output = output
        self.map = OutputMap.from_airframe(airframe, len(ms.idl("actuator_servos")().control), safe_controls)
        self.wrench = WrenchNormalisation(airframe) if output == "wrench" else None
        self._collective = collective_thrust(airframe) if land_detector_thrust else None
        self._ocm_cls, self._motors_cls = ms.idl("offboard_control_mode"), ms.idl("actuator_motors")
        self._servos_cls = ms.idl("actuator_servos")
        self._thrust_cls, self._torque_cls = ms.idl("vehicle_thrust_setpoint"), ms.idl("vehicle_torque_setpoint")
        self.control_period_s = 1.0 / control_rate_hz if control_rate_hz else None
        self._clock_us: int | None = None
        self._sample_us = 0
        self._answer_due = False
        self._answered_us = -1
        self._hold: tuple | None = None
        self._hold_period_s = 0.05
        self._last_sent_s = 0.0
        self._last_ocm_s = 0.0
        self.due_s = math.inf
        core.add_timer(self)

    @property
    def max_controls(self) -> int:
        return self.map.n

    def default_control_rate(self, rate_hz: float) -> None:
        if self.control_period_s is None:
            self.control_period_s = 1.0 / rate_hz

    # ------------------------------------------------------------------ the clock

    def state_handed_out(self) -> None:
        self._answer_due = True

    def answer_in_wait(self, ev) -> None:
        """A new state arrived inside the link's own waits: answer it with the held setpoint (a sample at the
        same vehicle time is not a new step)."""
        last = self._answered_us
        if ev.time_us > last or ev.time_us < last - 1_000_000:
            self._answered_us = ev.time_us
            self._answer_due = True
            if self._hold is not None:
                self._send(self._hold)

    def _stamps(self) -> tuple[int, int]:
        latest = self._states.latest
        if self._answer_due:
            self._answer_due = False
            if latest is not None:
                self._sample_us = latest.time_us
                if self.control_period_s:
                    if self._clock_us is None:
                        self._clock_us = latest.time_us
                    else:
                        self._clock_us += int(round(self.control_period_s * 1e6))
        if self._clock_us is not None:
            return self._clock_us, self._sample_us
        t = latest.time_us if latest is not None else 0
        return t, (self._sample_us or t)

    # ------------------------------------------------------------------ sending

    def send(self, controls: Sequence[float]) -> int:
        return self._send(controls)

    def _send(self, controls: Sequence[float]) -> int:
        values = self.map.checked(controls, self._stats)
        stamp, sample = self._stamps()
        core, st = self._core, self._stats
        direct = self.wrench is None
        core.write("offboard_control_mode", self._ocm_cls(timestamp=stamp, direct_actuator=direct,
                                                           thrust_and_torque=not direct))
        st.offboard_mode_msgs += 1
        if direct:
            motors, servos = self.map.split(values)
            if self.map.uses_servos:
                core.write("actuator_servos", self._servos_cls(timestamp=stamp, timestamp_sample=sample,
                                                               control=servos))
            core.write("actuator_motors", self._motors_cls(timestamp=stamp, timestamp_sample=sample,
                                                           control=motors))
            if self._collective is not None:
                core.write("vehicle_thrust_setpoint", self._thrust_cls(
                    timestamp=stamp, timestamp_sample=sample, xyz=self._collective(values)))
                st.thrust_msgs += 1
        else:
            thrust, torque = self.wrench.normalise(*self.wrench.wrench_of_controls(values))
            core.write("vehicle_thrust_setpoint", self._thrust_cls(timestamp=stamp, timestamp_sample=sample,
                                                                   xyz=thrust))
            core.write("vehicle_torque_setpoint", self._torque_cls(timestamp=stamp, timestamp_sample=sample,
                                                                   xyz=torque))
            st.thrust_msgs += 1
            st.torque_msgs += 1
        st.actuator_msgs += 1
        self._last_sent_s = self._last_ocm_s = now = time.monotonic()
        if self._hold is not None:
            self.due_s = now + min(self._hold_period_s, OCM_HEARTBEAT_S)
        return time.perf_counter_ns()

    # ------------------------------------------------------------------ the held setpoint

    def hold_setpoint(self, controls: Sequence[float] | None, rate_hz: float = 20.0) -> None:
        if controls is None:
            self._hold = None
            self.due_s = math.inf
            return
        if len(controls) > self.map.n:
            raise ValueError(f"at most {self.map.n} controls, got {len(controls)}")
        if not rate_hz > 0.0:
            raise ValueError("rate_hz must be > 0")
        self._hold = tuple(float(c) for c in controls)
        self._hold_period_s = 1.0 / rate_hz
        self.due_s = self._last_sent_s + min(self._hold_period_s, OCM_HEARTBEAT_S)

    def send_held(self) -> None:
        if self._hold is not None:
            self._send(self._hold)

    def run_due(self, now: float) -> None:
        """(timer) the held setpoint after one hold period; the offboard heartbeat alone in between."""
        if self._hold is None:
            self.due_s = math.inf
            return
        if now - self._last_sent_s >= self._hold_period_s - 1e-4:
            self._send(self._hold)
            return
        stamp, _ = self._stamps()
        self._core.write("offboard_control_mode", self._ocm_cls(
            timestamp=stamp, direct_actuator=self.wrench is None, thrust_and_torque=self.wrench is not None))
        self._stats.offboard_mode_msgs += 1
        self._last_ocm_s = now
        self.due_s = min(self._last_sent_s + self._hold_period_s, now + OCM_HEARTBEAT_S)
