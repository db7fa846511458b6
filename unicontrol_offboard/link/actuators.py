"""Actuator output of the MAVLink session: SET_ACTUATOR_CONTROL_TARGET (139), the control clock and the held
setpoint stream (the actuator half of MAVSDK's ``Offboard``).

``controls`` are the allocated, normalised actuator signals in the airframe's output order (PX4's output
functions; motors in [0, 1], servos in [-1, 1]), at most 8 (one group, ``group_mlx = 0``), padded with 0.
A NaN/inf is never sent: it is replaced by the session's safe value for that channel; values outside
[-1, 1] are clipped; both are counted in ``stats``.

``time_usec`` — the *control clock*, unless the caller passes one. It starts at the timestamp of the first
state answered and advances by ``control_period_s`` for each new state answered; repeated sends (the held
setpoint) carry the same stamp. A lockstep simulator that takes its step from consecutive stamps (our
software Pixhawk: 1..100 ms, else SIM_LOCKSTEP_DT) so advances exactly one control period per state —
stamping with the state's own time instead would feed whatever period the simulator happened to use back
to it. Without ``control_period_s`` (no ``request_streams`` and none given) the stamp is the latest state's
timestamp. PX4 ≤ v1.13 does not use the field for actuator control.
"""

from __future__ import annotations

import math
import time
from typing import Protocol, Sequence

from pymavlink.dialects.v20 import common as mavlink

from mavio.codec import constructor
from .errors import LinkError
from .interface import StateEvent

N_CONTROLS = 8
_ZEROS = [0.0] * N_CONTROLS
_set_actuator_control_target = constructor(mavlink.MAVLink_set_actuator_control_target_message)


class StateSource(Protocol):
    """What the actuator output needs from the telemetry: the latest state (for the control clock)."""

    @property
    def latest(self) -> StateEvent | None: ...


class ActuatorOutput:
    """Owns the control clock, the safe values, the held setpoint and when a setpoint was last sent."""

    def __init__(self, core, states: StateSource, *, safe_controls: Sequence[float] | None = None,
                 control_rate_hz: float | None = None):
        self._core = core
        self._vehicle = core.vehicle
        self._stats = core.stats
        self._states = states
        self.control_period_s = 1.0 / control_rate_hz if control_rate_hz else None
        self.safe_controls = tuple(safe_controls) if safe_controls is not None else (0.0,) * N_CONTROLS
        if len(self.safe_controls) != N_CONTROLS or not all(math.isfinite(c) for c in self.safe_controls):
            raise ValueError(f"safe_controls must be {N_CONTROLS} finite values")
        self._clock_us: int | None = None
        self._answer_due = False  # a new state was handed out and not answered yet
        self._answered_us = -1  # vehicle time of the last state answered inside a wait (answer_in_wait)
        self._hold: tuple | None = None
        self._hold_period_s = 0.05
        self._last_sent_s = 0.0
        self.due_s = math.inf  # (Timer) when the held setpoint is due again: inf while none is held
        core.add_timer(self)

    def default_control_rate(self, rate_hz: float) -> None:
        """The control clock's period, unless one was given (``control_rate_hz``)."""
        if self.control_period_s is None:
            self.control_period_s = 1.0 / rate_hz

    # ------------------------------------------------------------------ sending

    def send_actuators(self, controls: Sequence[float], time_usec: int | None = None, group: int = 0) -> int:
        """Send SET_ACTUATOR_CONTROL_TARGET (module docstring). Returns ``time.perf_counter_ns()`` right after
        the send, for the runner's state-arrival → actuator-send latency."""
        if len(controls) > N_CONTROLS:
            raise ValueError(f"SET_ACTUATOR_CONTROL_TARGET carries {N_CONTROLS} controls, got {len(controls)}")
        return self._send(controls, time_usec, group)

    def state_handed_out(self) -> None:
        """A new state went to the caller: the next setpoint answers it (the control clock advances)."""
        self._answer_due = True

    def answer_in_wait(self, ev: StateEvent) -> None:
        """A new state arrived inside one of the session's own waits: answer it with the held setpoint. A state
        repeated at the same vehicle time (a lockstep simulator streaming its frozen first step, say) is not a
        new step: answering it would step the simulation twice for one state."""
        last = self._answered_us
        if ev.time_us > last or ev.time_us < last - 1_000_000:  # (a clock that jumps back: a reboot)
            self._answered_us = ev.time_us
            self._answer_due = True
            if self._hold is not None:
                self._send(self._hold, None)

    def send_held(self) -> None:
        """Send the held setpoint now (nothing if none is held)."""
        if self._hold is not None:
            self._send(self._hold, None)

    def _stamp(self) -> int:
        latest = self._states.latest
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

    def _send(self, controls, time_usec, group: int = 0) -> int:
        v = self._vehicle
        if v.system_id is None:
            raise LinkError(f"{self._core.url}: not connected to a vehicle yet (call connect())")
        values = [float(c) for c in controls]
        n = len(values)
        if n and not (-1.0 <= min(values) and max(values) <= 1.0 and math.isfinite(sum(values))):
            values = self._checked(values)  # NaN/inf or out of range somewhere: the careful path
        if n < N_CONTROLS:
            values += _ZEROS[n:]
        stamp = self._stamp()
        self._core.send_message(_set_actuator_control_target(
            stamp if time_usec is None else int(time_usec), group, v.system_id, v.component_id, values))
        self._stats.actuator_msgs += 1
        self._last_sent_s = now = time.monotonic()
        if self._hold is not None:
            self.due_s = now + self._hold_period_s
        return time.perf_counter_ns()

    def _checked(self, values: list) -> list:
        """NaN/inf -> the channel's safe value, outside [-1, 1] -> clipped; both counted."""
        st, safe = self._stats, self.safe_controls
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

    # ------------------------------------------------------------------ the held setpoint

    def hold_setpoint(self, controls: Sequence[float] | None, rate_hz: float = 20.0) -> None:
        """Keep sending ``controls`` whenever nothing was sent for ``1/rate_hz``, and on every new state inside
        the session's own waits (commands, confirmations, stream checks) so that a lockstep simulation keeps
        stepping. ``None`` stops it. PX4 needs this stream before and while it enters OFFBOARD."""
        if controls is None:
            self._hold = None
            self.due_s = math.inf
            return
        if len(controls) > N_CONTROLS:
            raise ValueError(f"at most {N_CONTROLS} controls, got {len(controls)}")
        if not rate_hz > 0.0:
            raise ValueError("rate_hz must be > 0")
        self._hold = tuple(float(c) for c in controls)
        self._hold_period_s = 1.0 / rate_hz
        self.due_s = self._last_sent_s + self._hold_period_s

    def run_due(self, now: float) -> None:
        """(:class:`~.core.Timer`) re-send the held setpoint: nothing was sent for one hold period."""
        if self._hold is not None:
            self._send(self._hold, None)
