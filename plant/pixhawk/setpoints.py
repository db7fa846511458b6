"""Offboard actuator setpoints over MAVLink: SET_ACTUATOR_CONTROL_TARGET (139) as PX4 ≤ v1.13 takes it with a
passthrough mixer and MAV_FWDEXTSP = 1.

Group 0 only: ``controls[i]`` → output i (PX4 output-function order), motors in [0, 1], servos in [-1, 1]. Every
valid 139 addressed to us is an offboard signal for the commander, whatever the mode (PX4 counts setpoints before
the switch), and becomes the flight stack's offboard setpoint, flown only when armed in OFFBOARD. NaN or a value
outside [-1, 1] rejects the message (the last good setpoint stays); a motor value in [-1, 0) is clamped to 0. With
MAV_FWDEXTSP = 0 the message is dropped before anything sees it (no setpoint, no offboard signal). Refusals are
counted and announced by a rate-limited STATUSTEXT. Every 139 but one of another group advances lockstep time.
"""

from __future__ import annotations

import math

_INF = (math.inf, -math.inf)


class ActuatorIntake:
    """``commander`` (offboard signal, arming, mode), ``flight`` (the setpoint, ``now_us``), ``params``
    (MAV_FWDEXTSP); ``announce(text, severity, key, every_s)``; ``stats`` counts."""

    def __init__(self, *, commander, flight, params, output_names, announce, stats):
        self._commander, self._flight, self._params = commander, flight, params
        self._announce, self._stats = announce, stats
        self._n = len(output_names)
        self._motors = [i for i, name in enumerate(output_names) if name.startswith("Motor")]

    def actuator_target(self, msg) -> bool:
        """Take one SET_ACTUATOR_CONTROL_TARGET addressed to us; True if it advances lockstep time."""
        stats, forwarded = self._stats, self._params.get_int("MAV_FWDEXTSP") == 1
        if msg.group_mlx != 0:
            if forwarded:
                self._commander.offboard_signal(self._flight.now_us)  # PX4 signals before it looks at the group
            stats.bad_group += 1
            self._announce(f"Actuator group {msg.group_mlx} unsupported (0 only)", "warning", key="group")
            return False
        vals = self._checked(msg)
        if vals is None:
            return True
        stats.setpoints += 1
        if not forwarded:
            # PX4 <= v1.13 drops the message before anything sees it: no setpoint and no offboard signal, so
            # OFFBOARD cannot be entered, and in OFFBOARD the stream counts as lost (COM_OF_LOSS_T). The message
            # still advances lockstep time: the simulation must not stall on it.
            stats.refused_not_forwarded += 1
            self._announce("Actuator setpoint ignored: MAV_FWDEXTSP=0", "warning", key="fwd", every_s=5.0)
            return True
        commander = self._commander
        commander.offboard_signal(self._flight.now_us)
        self._flight.set_offboard_setpoint(vals)
        if not commander.armed:
            stats.refused_disarmed += 1
            self._announce("Actuator setpoint ignored: disarmed", "info", key="disarmed", every_s=5.0)
        elif commander.mode != "OFFBOARD":
            stats.refused_not_offboard += 1
            self._announce("Actuator setpoint ignored: not OFFBOARD", "info", key="not_offboard", every_s=5.0)
        else:
            stats.setpoints_applied += 1
        return True

    def _checked(self, msg) -> list[float] | None:
        """The controls of our outputs, motors clamped at 0; None (counted, announced) if NaN or out of range."""
        vals = [float(v) for v in msg.controls[:self._n]]
        total = sum(vals)
        if (total != total or total in _INF) and any(v != v or math.isinf(v) for v in vals):
            self._stats.rejected_nan += 1
            self._announce("Actuator setpoint with NaN rejected", "warning", key="nan")
            return None
        if vals and (min(vals) < -1.0 or max(vals) > 1.0):
            self._stats.rejected_range += 1
            self._announce("Actuator setpoint outside [-1, 1] rejected", "warning", key="range")
            return None
        for i in self._motors:
            if vals[i] < 0.0:
                vals[i] = 0.0
                self._stats.clamped += 1
        return vals
