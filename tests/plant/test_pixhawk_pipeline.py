"""The lockstep pipeline (plant/pixhawk/runner.py): the estimate streams of a period's end go out at its
start, and everything on the wire is what the unpipelined loop sends, to the bit; the software Pixhawk
honours SET_MESSAGE_INTERVAL -1 (stop) and 0 (default rate) per link, as PX4 does."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from tests.plant.mav_peer import software_pixhawk

M = mavlink
STREAMS = ("ODOMETRY", "ATTITUDE", "ATTITUDE_QUATERNION", "LOCAL_POSITION_NED", "HEARTBEAT", "HIGHRES_IMU")


def vehicle(pipeline: bool):
    return software_pixhawk(seed=5, initial="air:10:0", lockstep=True, frozen_start=True, exchange_steps=5,
                            pipeline=pipeline, lockstep_wait_s=5.0)


def _fly(pipeline: bool, periods: int = 120):
    """Lockstep periods at 200 Hz (control-clock stamps), hover-ish throttle; every stream message received."""
    with vehicle(pipeline) as (c, loop):
        for mid, hz in ((M.MAVLINK_MSG_ID_ODOMETRY, 200), (M.MAVLINK_MSG_ID_ATTITUDE, 100),
                        (M.MAVLINK_MSG_ID_HIGHRES_IMU, 100)):
            assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, mid, 1e6 / hz).result == M.MAV_RESULT_ACCEPTED
        c.actuators([0.4] * 4)  # lockstep starts: one period, then the world waits for the next message
        last = None
        while (m := c.recv(timeout_s=0.3)) is not None:  # the frozen start's wall-clock streams, then period 1's
            last = m if m.get_type() == "ODOMETRY" else last
        got, t0 = [last], last.time_usec
        for k in range(1, periods):
            c.actuators([0.4] * 4, t_us=t0 + 5000 * k)
            while True:  # everything up to this period's ODOMETRY
                m = c.recv(list(STREAMS), 10.0)
                assert m is not None
                got.append(m)
                if m.get_type() == "ODOMETRY":
                    break
        assert loop.engaged and loop.lockstep_periods >= periods - 1  # the last one may still be stepping
        assert loop.fallbacks == 0
    return got


def _content(msgs, name):
    out = []
    for m in msgs:
        if m.get_type() == name:
            out.append(tuple(getattr(m, f) for f in m.get_fieldnames()))
    return out


def test_pipelined_lockstep_sends_what_the_sequential_loop_sends():
    a, b = _fly(pipeline=False), _fly(pipeline=True)
    od_a, od_b = _content(a, "ODOMETRY"), _content(b, "ODOMETRY")
    assert len(od_a) == 120 and od_a == od_b  # the states the offboard computer acts on, to the bit
    for name in ("ATTITUDE", "ATTITUDE_QUATERNION", "LOCAL_POSITION_NED"):  # sent ahead too, in the same order
        assert _content(a, name) == _content(b, name), name
    imu_a = {m.time_usec: _content([m], "HIGHRES_IMU") for m in a if m.get_type() == "HIGHRES_IMU"}
    imu_b = {m.time_usec: _content([m], "HIGHRES_IMU") for m in b if m.get_type() == "HIGHRES_IMU"}
    common = imu_a.keys() & imu_b.keys()
    assert len(common) > 50 and all(imu_a[t] == imu_b[t] for t in common)  # the sensors at the period's end
    times = [m.time_usec for m in b if m.get_type() == "ODOMETRY"]
    assert all(t1 - t0 == 5000 for t0, t1 in zip(times, times[1:]))  # one fresh state per period


def test_message_interval_minus_one_stops_a_stream_and_zero_restores_its_default():
    with vehicle(pipeline=True) as (c, loop):
        ss = loop.px.mavlink.telemetry.stream_sets["offboard"]
        att = M.MAVLINK_MSG_ID_ATTITUDE
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ODOMETRY, 5000).result == \
            M.MAV_RESULT_ACCEPTED  # one state per period
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, att, -1).result == M.MAV_RESULT_ACCEPTED
        assert c.command(M.MAV_CMD_GET_MESSAGE_INTERVAL, att).result == M.MAV_RESULT_ACCEPTED
        assert c.recv("MESSAGE_INTERVAL", cond=lambda m: m.message_id == att).interval_us == -1
        assert ss.interval_us[att] == -1
        c.actuators([0.4] * 4)  # lockstep: the world moves one period per actuator message
        while c.recv(timeout_s=0.3) is not None:  # what was queued before
            pass
        for _ in range(20):
            c.actuators([0.4] * 4)
            m = c.recv(["ODOMETRY", "ATTITUDE"], 10.0)
            assert m.get_type() == "ODOMETRY"  # no ATTITUDE: stopped
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, att, 0).result == M.MAV_RESULT_ACCEPTED
        assert ss.interval_us[att] == ss.default_us[att] == 10_000  # PX4's onboard default, 100 Hz
        c.actuators([0.4] * 4)
        assert c.recv("ATTITUDE", 10.0) is not None
        assert loop.engaged and loop.fallbacks == 0
