"""The software Pixhawk's land detector (PX4's land_detector module, simplified), run at 50 Hz on the estimate.

Landed when slow and not pushing, held for 0.5 s. Multicopter: |v_d| < 0.5 m/s, horizontal < 1 m/s, disarmed or
rotor thrust below 0.7 of the weight (in free air that thrust would take the vehicle down past 0.5 m/s within the
0.5 s). Fixed wing: |v_d| < 0.5 m/s, horizontal < 4 m/s, disarmed or throttle below 0.25 (an agile fixed wing
hovering on its propeller is slow too, but needs about 0.6 throttle). The thrust comes from the outputs and the
autopilot's own rotor figures (:class:`plant.pixhawk.airframe.PixhawkAirframe`).
"""

from __future__ import annotations

import math

from plant.pixhawk.airframe import PixhawkAirframe

G = 9.80665
PERIOD_US = 20_000  # 50 Hz
HOLD_US = 500_000


def mean_throttle(outputs, motors) -> float:
    """The mean of the motor outputs (indices ``motors``); 0 without motors."""
    return sum(outputs[i] for i in motors) / len(motors) if motors else 0.0


class LandDetector:
    def __init__(self, af: PixhawkAirframe, output_names, landed: bool = True):
        self._mc = af.kind == "multicopter"
        self._motors = [i for i, name in enumerate(output_names) if name.startswith("Motor")]
        self._rotor_outputs = [r.output for r in af.rotors]
        self._k_t, self._idle, self._span = af.k_t, af.idle_rpm, af.max_rpm - af.idle_rpm
        self._weight_n = af.mass_kg * G
        self._landed = landed
        self._since_us: int | None = None
        self._next_us = 0

    @property
    def landed(self) -> bool:
        return self._landed

    def due(self, now_us: int) -> bool:
        """Whether a detection is due at ``now_us`` (50 Hz); the next one is then a period later."""
        if now_us < self._next_us:
            return False
        self._next_us = now_us + PERIOD_US
        return True

    def thrust_ratio(self, outputs) -> float:
        """Multicopter: total rotor thrust of these outputs over the weight; fixed wing: the mean throttle."""
        if not self._mc:
            return mean_throttle(outputs, self._motors)
        idle, span, k_t, total = self._idle, self._span, self._k_t, 0.0
        for k in self._rotor_outputs:
            v = outputs[k]
            rpm = idle + (0.0 if v < 0.0 else 1.0 if v > 1.0 else v) * span
            total += k_t * rpm * rpm
        return total / self._weight_n

    def update(self, now_us: int, est, armed: bool, outputs) -> bool:
        """The verdict at ``now_us`` from the estimate and the outputs flown until now."""
        v = est.vel_ned_m_s
        vh = math.hypot(v[0], v[1])
        ratio = self.thrust_ratio(outputs)
        if self._mc:
            cond = abs(v[2]) < 0.5 and vh < 1.0 and (not armed or ratio < 0.7)
        else:
            cond = abs(v[2]) < 0.5 and vh < 4.0 and (not armed or ratio < 0.25)
        if not cond:
            self._landed, self._since_us = False, None
        elif not self._landed:
            if self._since_us is None:
                self._since_us = now_us
            elif now_us - self._since_us >= HOLD_US:
                self._landed = True
        return self._landed
