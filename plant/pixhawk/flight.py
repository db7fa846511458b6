"""The software Pixhawk's flight stack tick: what runs on every IMU sample (every HIL_SENSOR), whatever face the
offboard computer talks to.

Per tick, at the sample's time: the commander's offboard-loss check (:meth:`Commander.tick`); at 50 Hz the land
detector on the estimate and the outputs flown so far, and the commander's auto-disarm on its verdict; then the
outputs of the mode flown — none while disarmed, terminated or in lockdown; the last offboard setpoint in
OFFBOARD; the Hold/Land controllers (:class:`plant.pixhawk.nav.Navigator`) in HOLD and LAND; idle otherwise
(the RC modes without RC). The flight stack owns the vehicle's clock (the time of the last IMU sample), the
offboard actuator setpoint and the outputs.
"""

from __future__ import annotations

from plant.pixhawk.commander import StatusChanged
from plant.pixhawk.land_detector import mean_throttle


class FlightStack:
    def __init__(self, *, commander, estimator, params, navigator, land_detector, output_names):
        self._commander, self._estimator, self._params = commander, estimator, params
        self._nav, self._land = navigator, land_detector
        self._n = len(output_names)
        self._motors = [i for i, name in enumerate(output_names) if name.startswith("Motor")]
        self._now_us = 0
        self._last_tick_us = 0
        self._outputs = [0.0] * self._n
        self._setpoint: list[float] | None = None

    @property
    def now_us(self) -> int:
        """The vehicle's time: the time of the last IMU sample (0 before the first)."""
        return self._now_us

    @property
    def outputs(self) -> list[float]:
        """The outputs of the last tick, in PX4 output-function order (motors 0..1, servos -1..1)."""
        return self._outputs

    @property
    def setpoint(self) -> list[float] | None:
        """The last offboard actuator setpoint (None before the first)."""
        return self._setpoint

    @property
    def landed(self) -> bool:
        return self._land.landed

    def throttle(self) -> float:
        """The mean motor output."""
        return mean_throttle(self._outputs, self._motors)

    def set_offboard_setpoint(self, values: list[float]) -> None:
        """An offboard actuator setpoint, checked by the face it came from: flown while in OFFBOARD and armed."""
        self._setpoint = values

    def on_commander(self, event) -> None:
        """Commander listener: Hold and Land start afresh when entered."""
        if type(event) is StatusChanged and event.nav_entry:
            self._nav.restart()

    def tick(self, now_us: int) -> list[float]:
        """One tick at the IMU sample's time ``now_us``; returns the outputs."""
        self._now_us = now_us
        dt = max(1e-6, (now_us - self._last_tick_us) * 1e-6) if self._last_tick_us else 1e-3
        self._last_tick_us = now_us
        commander = self._commander
        commander.tick(now_us)
        est = None
        if self._land.due(now_us):
            est = self._estimator.estimate(now_us)
            if est is not None:
                landed = self._land.update(now_us, est, commander.armed, self._outputs)
                commander.land_detected(now_us, landed)
        self._outputs = self._compute_outputs(est, dt)
        return self._outputs

    def _compute_outputs(self, est, dt: float) -> list[float]:
        commander = self._commander
        if commander.outputs_off:
            return [0.0] * self._n
        mode = commander.mode
        if mode == "OFFBOARD":
            return list(self._setpoint) if self._setpoint is not None else [0.0] * self._n
        if mode == "HOLD" or mode == "LAND":
            est = est or self._estimator.estimate(self._now_us)
            if est is None:
                return [0.0] * self._n
            return self._nav.outputs(est, dt, mode == "LAND", self._params["MPC_LAND_SPEED"], self._land.landed)
        return [0.0] * self._n  # MANUAL & co. without RC: motors idle
