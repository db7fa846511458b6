"""A PX4-like vehicle peer with fault injection, for the runner's failsafe tests.

It extends the link tests' :class:`~tests.link.fake_vehicle.FakeVehicle` (a real MAVLink endpoint on a real
loopback UDP socket, pymavlink only, never importing ``unicontrol_offboard``). Faults start ``fault_after_s``
seconds after the vehicle entered OFFBOARD (main mode 6):

* ``"gap"`` — ODOMETRY stops (HEARTBEATs and command answers go on): a state stream gap;
* ``"nan"`` — ODOMETRY carries NaN in the position and the quaternion;
* ``"mode"`` — the vehicle leaves OFFBOARD by itself for POSCTL, as when a pilot takes over with the RC.

The vehicle hovers at ``p = (0, 0, -5)`` with the identity attitude and reports IN_AIR (so the runner does
not disarm it when it leaves offboard).
"""

from __future__ import annotations

import math
import time

from pymavlink.dialects.v20 import common as mavlink

from ..link.fake_vehicle import NAN21, FakeVehicle, UdpIO

MAIN_OFFBOARD, MAIN_AUTO, SUB_AUTO_LOITER, MAIN_POSCTL = 6, 4, 3, 3
HOVER_STATE = dict(p=(0.0, 0.0, -5.0), v_ned=(0.0, 0.0, 0.0), v_body=(0.0, 0.0, 0.0), q=(1.0, 0.0, 0.0, 0.0),
                   omega=(0.0, 0.0, 0.0))


class FaultyVehicle(FakeVehicle):
    def __init__(self, *, fault: str | None = None, fault_after_s: float = 0.5, **kwargs):
        kwargs.setdefault("landed_state", mavlink.MAV_LANDED_STATE_IN_AIR)
        kwargs.setdefault("state", dict(HOVER_STATE))
        super().__init__(UdpIO(None), **kwargs)  # peer None: answer whoever writes first (the offboard side)
        if fault not in (None, "gap", "nan", "mode"):
            raise ValueError(fault)
        self.fault = fault
        self.fault_after_s = fault_after_s
        self.offboard_since: float | None = None
        self.fault_since: float | None = None
        self.actuator_msgs_at_fault: int | None = None

    @property
    def port(self) -> int:
        return self.io.address[1]

    @property
    def main_mode(self) -> int:
        return (self.custom_mode >> 16) & 0xFF

    def offboard_for(self) -> float:
        """Seconds since the vehicle entered OFFBOARD (0 before)."""
        return 0.0 if self.offboard_since is None else time.monotonic() - self.offboard_since

    def _fault_active(self) -> bool:
        now = time.monotonic()
        if self.offboard_since is None:
            if self.main_mode != MAIN_OFFBOARD:
                return False
            self.offboard_since = now
        if self.fault is None or now - self.offboard_since < self.fault_after_s:
            return False
        if self.fault_since is None:
            self.fault_since = now
            self.actuator_msgs_at_fault = len(self.actuator_controls())
            if self.fault == "mode":
                self.custom_mode = MAIN_POSCTL << 16  # the next HEARTBEAT (20 Hz) says so
        return True

    def _stream(self, mid):
        if mid == mavlink.MAVLINK_MSG_ID_ODOMETRY and self._fault_active() and self.fault != "mode":
            if self.fault == "gap":
                return None
            nan = math.nan
            return mavlink.MAVLink_odometry_message(
                self.now_us(), mavlink.MAV_FRAME_LOCAL_NED, self.child_frame_id, nan, 0.0, -5.0, [nan, 0, 0, 0],
                0, 0, 0, 0, 0, 0, NAN21, NAN21, 0, mavlink.MAV_ESTIMATOR_TYPE_AUTOPILOT, 100)
        return super()._stream(mid)

    # ------------------------------------------------------------ what the offboard side sent
    def actuator_controls(self) -> list[list[float]]:
        return [list(m.controls) for m in self.received_of("SET_ACTUATOR_CONTROL_TARGET")]

    def command_longs(self):
        return self.received_of("COMMAND_LONG")

    def mode_commands(self) -> list[tuple[int, int]]:
        """(main, sub) of every DO_SET_MODE received, in order."""
        return [(int(m.param2), int(m.param3)) for m in self.command_longs()
                if m.command == mavlink.MAV_CMD_DO_SET_MODE]

    def arm_commands(self):
        return [m for m in self.command_longs() if m.command == mavlink.MAV_CMD_COMPONENT_ARM_DISARM and m.param1 == 1]

    def wait_for(self, predicate, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            time.sleep(0.02)
        return predicate()
