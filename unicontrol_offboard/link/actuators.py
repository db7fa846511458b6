"""Actuator output of :class:`~.session.Session`: SET_ACTUATOR_CONTROL_TARGET (139) and the setpoint stream.

``controls`` are the allocated, normalised actuator signals in the airframe's output order (PX4's output
functions; motors in [0, 1], servos in [-1, 1]), at most 8 (one group, ``group_mlx = 0``), padded with 0.
A NaN/inf is never sent: it is replaced by the session's safe value for that channel; values outside
[-1, 1] are clipped; both are counted in ``stats``.

``time_usec`` — the session's *control clock*, unless the caller passes one. It starts at the timestamp of
the first state answered and advances by ``control_period_s`` for each new state answered; repeated sends
(the held setpoint) carry the same stamp. A lockstep simulator that takes its step from consecutive stamps
(our software Pixhawk: 1..100 ms, else SIM_LOCKSTEP_DT) so advances exactly one control period per state —
stamping with the state's own time instead would feed whatever period the simulator happened to use back
to it. Without ``control_period_s`` (no ``request_streams`` and none given) the stamp is the latest state's
timestamp. PX4 ≤ v1.13 does not use the field for actuator control.
"""

from __future__ import annotations

import math
import time
from typing import Sequence

from pymavlink.dialects.v20 import common as mavlink

from mavio.codec import constructor
from .errors import LinkError

N_CONTROLS = 8
_ZEROS = [0.0] * N_CONTROLS
_set_actuator_control_target = constructor(mavlink.MAVLink_set_actuator_control_target_message)


class ActuatorOutput:
    """Mixin of :class:`Session` (uses ``vehicle``, ``stats``, ``send_message``, ``latest``, ``_wait_for``)."""

    control_period_s: float | None = None
    _clock_us: int | None = None
    _answer_due = False  # a new state was handed out and not answered yet

    def send_actuators(self, controls: Sequence[float], time_usec: int | None = None, group: int = 0) -> int:
        """Send SET_ACTUATOR_CONTROL_TARGET (module docstring). Returns ``time.perf_counter_ns()`` right after
        the send, for the runner's state-arrival → actuator-send latency."""
        if len(controls) > N_CONTROLS:
            raise ValueError(f"SET_ACTUATOR_CONTROL_TARGET carries {N_CONTROLS} controls, got {len(controls)}")
        return self._send_controls(controls, time_usec, group)

    def _stamp(self) -> int:
        latest = self.latest
        if self._answer_due:
            self._answer_due = False
            if self.control_period_s and latest is not None:
                if self._clock_us is None:
                    self._clock_us = latest.time_us
                else:
                    self._clock_us += int(round(self.control_period_s * 1e6))
        if self._clock_us is not None:
            return self._clock_us
        return latest.time_us if latest is not None else 0

    def _send_controls(self, controls, time_usec, group: int = 0) -> int:
        v = self.vehicle
        if v.system_id is None:
            raise LinkError(f"{self.url}: not connected to a vehicle yet (call connect())")
        values = [float(c) for c in controls]
        n = len(values)
        if n and not (-1.0 <= min(values) and max(values) <= 1.0 and math.isfinite(sum(values))):
            values = self._checked(values)  # NaN/inf or out of range somewhere: the careful path
        if n < N_CONTROLS:
            values += _ZEROS[n:]
        stamp = self._stamp()
        self.send_message(_set_actuator_control_target(
            stamp if time_usec is None else int(time_usec), group, v.system_id, v.component_id, values))
        self.stats.actuator_msgs += 1
        self._last_actuator_s = time.monotonic()
        return time.perf_counter_ns()

    def _checked(self, values: list) -> list:
        """NaN/inf -> the channel's safe value, outside [-1, 1] -> clipped; both counted."""
        st, safe = self.stats, self.safe_controls
        out = []
        for i, c in enumerate(values):
            if not math.isfinite(c):
                st.controls_nonfinite += 1
                c = safe[i]
            elif c > 1.0 or c < -1.0:
                st.controls_clipped += 1
                c = 1.0 if c > 1.0 else -1.0
            out.append(c)
        return out

    def hold_setpoint(self, controls: Sequence[float] | None, rate_hz: float = 20.0) -> None:
        """Keep sending ``controls`` whenever nothing was sent for ``1/rate_hz``, and on every new state inside
        the session's own waits (commands, confirmations, stream checks) so that a lockstep simulation keeps
        stepping. ``None`` stops it. PX4 needs this stream before and while it enters OFFBOARD."""
        if controls is None:
            self._hold = None
            return
        if len(controls) > N_CONTROLS:
            raise ValueError(f"at most {N_CONTROLS} controls, got {len(controls)}")
        if not rate_hz > 0.0:
            raise ValueError("rate_hz must be > 0")
        self._hold = tuple(float(c) for c in controls)
        self._hold_period_s = 1.0 / rate_hz

    def stream_setpoints(self, controls: Sequence[float], duration_s: float, rate_hz: float = 20.0) -> None:
        """Hold ``controls`` and pump for ``duration_s`` (the hold stays on afterwards)."""
        self.hold_setpoint(controls, rate_hz)
        self._send_controls(self._hold, None)
        self._wait_for(lambda: False, duration_s)
