"""Offboard procedures (MAVSDK's ``Offboard``): enter OFFBOARD behind a live setpoint stream, leave it for
Hold (or Land), and the two steps of closing — leave OFFBOARD if we entered it, disarm when landed.

Leaving offboard goes to PX4 **AUTO.LOITER** ("Hold": main mode 4, sub mode 3). POSCTL would be the other
choice, but PX4 refuses or fails-safe out of POSCTL without RC sticks, which an offboard-only setup does not
have; Hold needs no pilot, holds position on a multicopter and loiters on a fixed-wing. PX4 refuses Hold
without a global position estimate (indoors, motion capture): then AUTO.LAND, which needs only a local one.
"""

from __future__ import annotations

import time
from typing import Sequence

from . import px4
from .errors import CommandDenied, ConfirmationTimeout

PRESTREAM_S = 0.5  # PX4 <= v1.13 enters OFFBOARD only behind a live setpoint stream (> 2 Hz)
PRESTREAM_COUNT = 10


class Offboard:
    """Owns whether *we* put the vehicle in OFFBOARD (so that closing leaves it only then)."""

    def __init__(self, core, action, actuators, states):
        self._core = core
        self._action = action
        self._actuators = actuators
        self._states = states
        self.entered = False

    def start(self, controls: Sequence[float], *, prestream_s: float = PRESTREAM_S,
              prestream_count: int = PRESTREAM_COUNT, rate_hz: float = 20.0, wall_clock: bool = True,
              **mode_options) -> None:
        """Stream ``controls`` first — at least ``prestream_count`` setpoints over ``prestream_s`` of wall or
        vehicle time, whichever passes first (in lockstep simulation the vehicle clock runs ahead) — then
        switch to OFFBOARD (main mode 6) and confirm it from the HEARTBEAT. The setpoint stays held: call
        ``hold_setpoint(None)`` once the loop sends its own.

        ``wall_clock=False`` (a lockstep simulation): vehicle time only, so that how long the prestream lasts
        — and with it the state the flight starts from — does not depend on how busy the machine is."""
        core, stats, states = self._core, self._core.stats, self._states
        core.require_vehicle()
        self._actuators.hold_setpoint(controls, rate_hz)
        n0, wall0 = stats.actuator_msgs, time.monotonic()
        veh0 = states.latest.time_us if states.latest is not None else None
        self._actuators.send_held()

        def streamed() -> bool:
            if stats.actuator_msgs - n0 < prestream_count:
                return False
            if wall_clock and time.monotonic() - wall0 >= prestream_s:
                return True
            return veh0 is not None and states.latest.time_us - veh0 >= prestream_s * 1e6

        core.wait_for(streamed, 2.0 * max(prestream_s, prestream_count / rate_hz) + 1.0)
        self.entered = True
        self._action.set_mode(px4.MAIN_OFFBOARD, 0, **mode_options)

    def leave(self, main: int = px4.MAIN_AUTO, sub: int = px4.SUB_AUTO_LOITER, **mode_options) -> None:
        """Switch from OFFBOARD to AUTO.LOITER (Hold) unless the vehicle already left OFFBOARD; Hold refused →
        AUTO.LAND, rather than leaving the vehicle in OFFBOARD with nobody sending setpoints."""
        try:
            if self._core.vehicle.main_mode == px4.MAIN_OFFBOARD:
                try:
                    self._action.set_mode(main, sub, **mode_options)
                except (CommandDenied, ConfirmationTimeout):
                    if (main, sub) != (px4.MAIN_AUTO, px4.SUB_AUTO_LOITER):
                        raise
                    self._action.set_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LAND, **mode_options)
        finally:
            self.entered = False
            self._actuators.hold_setpoint(None)

    # ------------------------------------------------------------------ closing

    def close_mode(self, leave: bool) -> None:
        """Closing, step 1: leave OFFBOARD if we entered it (and the link still works)."""
        core = self._core
        if leave and self.entered and not core.closed and core.vehicle.locked:
            self.leave()

    def close_disarm(self, disarm: bool | None) -> None:
        """Closing, step 2: disarm if ``disarm``, or (``None``) if the vehicle says it is on the ground."""
        core = self._core
        v = core.vehicle
        if not v.locked or core.closed or not v.armed:
            return
        if disarm or (disarm is None and v.on_ground):
            self._action.disarm()
