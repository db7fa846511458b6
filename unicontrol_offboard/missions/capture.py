"""Line capture by a coordinated turn, for aircraft that turn by banking (the fixed-wing).

The paper's controller tracks a full reference attitude (Sect. 3.3); a line segment whose heading is far
from the aircraft's asks it for a large rotation about its body z axis, which only the rudder can make. In
forward flight the rudder cannot yaw a fixed-wing much against its directional stability, so the aircraft
skids round slowly (or, banked, not at all) while the position controller's Θ sits at its 45° limit.

Trajectory generation is where this belongs (the paper: the maneuvers' references are heuristic). While
the aircraft is far from the line or far off its heading, the reference becomes a coordinated turn onto an
intercept course: bank φ = clamp(k_φ Δψ, ±φ_max) towards the course, the reference heading advancing at
the turn rate of that bank, ψ̇ = g tan φ / V, and leashed to within ``lead_max`` of the aircraft's own
heading (the reference never runs away from a vehicle that lags), ω_ref = ψ̇ about the inertial down axis.
The intercept course is ``line heading − atan(cross-track / intercept distance)`` (at most 45° off the
line). Horizontal position is not referenced during the capture (only the line's altitude); ordinary line
tracking resumes once the aircraft is within ``exit_cross_m`` of the line and ``exit_heading`` of its
heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..frames import GRAVITY_M_S2 as G
from ..frames import wrap_pi as _wrap


@dataclass
class TurnCapture:
    bank_max_rad: float = math.radians(45.0)
    bank_gain: float = 1.0  # rad of bank per rad of heading error
    intercept_distance_m: float = 15.0
    intercept_max_rad: float = math.radians(45.0)
    enter_heading_rad: float = math.radians(25.0)
    enter_cross_m: float = 3.0
    exit_heading_rad: float = math.radians(8.0)
    exit_cross_m: float = 1.0
    lead_max_rad: float = math.radians(15.0)
    min_speed_m_s: float = 4.0
    # state
    active: bool = False
    psi_ref: float = 0.0
    t_last: float | None = None

    def course(self, line_heading: float, cross_m: float) -> float:
        """The intercept course onto the line (rad)."""
        off = math.atan2(cross_m, self.intercept_distance_m)
        return _wrap(line_heading - max(-self.intercept_max_rad, min(self.intercept_max_rad, off)))

    def update(self, t: float, line_heading: float, cross_m: float, heading_now: float,
               speed_m_s: float) -> tuple[float, float, float] | None:
        """(bank φ, reference heading ψ_ref, turn rate ψ̇) while capturing, else None (track the line)."""
        target = self.course(line_heading, cross_m)
        if not self.active:
            if abs(_wrap(target - heading_now)) > self.enter_heading_rad or abs(cross_m) > self.enter_cross_m:
                self.active, self.psi_ref, self.t_last = True, heading_now, t
        elif abs(cross_m) < self.exit_cross_m and abs(_wrap(line_heading - heading_now)) < self.exit_heading_rad:
            self.active = False
        if not self.active:
            self.t_last = t
            return None
        dt = max(0.0, t - self.t_last) if self.t_last is not None else 0.0
        self.t_last = t
        err = _wrap(target - self.psi_ref)
        bank = max(-self.bank_max_rad, min(self.bank_max_rad, self.bank_gain * err))
        rate = G * math.tan(bank) / max(self.min_speed_m_s, speed_m_s)
        step = rate * dt
        psi = target if abs(step) >= abs(err) else self.psi_ref + step
        lead = _wrap(psi - heading_now)
        self.psi_ref = _wrap(heading_now + max(-self.lead_max_rad, min(self.lead_max_rad, lead)))
        return bank, self.psi_ref, rate
