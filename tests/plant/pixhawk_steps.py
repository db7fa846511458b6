"""Steps the software-Pixhawk tests share: a lockstep vehicle on a real plant with its log, stream rates, the
first actuator message, one control period, arming in OFFBOARD, and INT32 parameters bytewise as PX4 sends them."""

from __future__ import annotations

import struct
from contextlib import contextmanager

from pymavlink.dialects.v20 import common as mavlink

from tests.plant.mav_peer import software_pixhawk

M = mavlink
LAND = (4 << 16) | (6 << 24)
CUSTOM = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED


def i2f(i: int) -> float:
    """An INT32 parameter value as it travels in PARAM_SET/PARAM_VALUE's float (bytewise)."""
    return struct.unpack("<f", struct.pack("<i", i))[0]


def f2i(f: float) -> int:
    return struct.unpack("<i", struct.pack("<f", f))[0]


@contextmanager
def lockstep_vehicle(params=None, frozen_start=False, wait_s=0.5, seed=11, initial="ground", airframe="quadrotor"):
    logs: list[str] = []
    with software_pixhawk(airframe=airframe, seed=seed, initial=initial, log=logs.append, lockstep=True,
                          params=params, frozen_start=frozen_start, lockstep_wait_s=wait_s) as (client, loop):
        yield client, loop, logs


def set_streams(c, hz=200):
    for mid in (M.MAVLINK_MSG_ID_ODOMETRY, M.MAVLINK_MSG_ID_ATTITUDE):
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, mid, 1e6 / hz).result == M.MAV_RESULT_ACCEPTED


def engage(c):
    """First actuator message (lockstep starts), then drop what the real-time prelude queued."""
    c.actuators([0.0] * 4)
    while c.recv(timeout_s=0.3) is not None:
        pass


def tick(c, controls, stamp_us=0):
    """Send one actuator message, return the ODOMETRY that follows the period it bought."""
    c.actuators(controls, t_us=stamp_us)
    return c.recv("ODOMETRY", 10.0)


def arm_offboard(c, hz=200):
    """State streams at ``hz``, lockstep engaged, a few idle periods, armed and in OFFBOARD."""
    set_streams(c, hz)
    engage(c)
    for _ in range(5):
        tick(c, [0.0] * 4)
    assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert c.command(M.MAV_CMD_DO_SET_MODE, CUSTOM, 6, 0).result == M.MAV_RESULT_ACCEPTED
