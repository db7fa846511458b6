"""The software Pixhawk towards an offboard computer, over real UDP sockets with a pymavlink client:
heartbeat and PX4 custom_mode, command ACKs (incl. UNSUPPORTED), offboard rules, streams, parameters."""

from __future__ import annotations

import math
import struct
import time

import pytest
from pymavlink.dialects.v20 import common as mavlink

from plant.physics.model import Plant, PlantConfig
from plant.pixhawk.runner import build_software_pixhawk
from tests.plant.mav_peer import run_in_thread, software_pixhawk
from tests.plant.pixhawk_steps import f2i, i2f

M = mavlink
OFFBOARD = 6 << 16


def vehicle(lockstep=False, params=None, airframe="quadrotor", initial="ground", **kw):
    return software_pixhawk(airframe=airframe, seed=7, initial=initial, lockstep=lockstep, params=params, **kw)


def test_heartbeat_identifies_px4_with_custom_mode_and_armed_flag():
    with vehicle() as (c, loop):
        hb = c.wait_heartbeat()
        assert hb.autopilot == M.MAV_AUTOPILOT_PX4 and hb.type == M.MAV_TYPE_QUADROTOR
        assert hb.base_mode & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        assert not hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
        assert hb.custom_mode == 1 << 16 and hb.system_status == M.MAV_STATE_STANDBY  # MANUAL
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        hb = c.recv("HEARTBEAT", cond=lambda m: m.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
        assert hb is not None and hb.system_status == M.MAV_STATE_ACTIVE
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 0).result == M.MAV_RESULT_ACCEPTED  # landed
        assert not loop.px.armed
        sys_status = c.recv("SYS_STATUS")
        assert sys_status.onboard_control_sensors_health & M.MAV_SYS_STATUS_SENSOR_3D_GYRO


def test_every_command_is_acked_unknown_ones_unsupported_long_and_int():
    with vehicle() as (c, loop):
        for use_int in (False, True):
            ack = c.command(M.MAV_CMD_DO_SET_SERVO, 1, 1500, use_int=use_int)  # not implemented here
            assert ack.result == M.MAV_RESULT_UNSUPPORTED
            ack = c.command(M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION, use_int=use_int)
            assert ack.result == M.MAV_RESULT_ACCEPTED
            av = c.recv("AUTOPILOT_VERSION")
            assert av.capabilities & M.MAV_PROTOCOL_CAPABILITY_MAVLINK2
            assert av.capabilities & M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
        # PX4 v1.13: a message it does not stream, or HEARTBEAT, is FAILED
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, 60000, 1000).result == M.MAV_RESULT_FAILED
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_HEARTBEAT, 1e5).result == M.MAV_RESULT_FAILED
        # a command for another system, or broadcast, is answered FAILED (and not executed)
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1, target=(42, 1)).result == M.MAV_RESULT_FAILED
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1, target=(0, 0)).result == M.MAV_RESULT_FAILED
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1, target=(1, 99)).result == M.MAV_RESULT_FAILED
        assert not loop.px.armed and loop.px.stats.wrong_target == 3
        assert c.command(M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1, target=(0, 0)).result == M.MAV_RESULT_ACCEPTED
        assert c.command(M.MAV_CMD_DO_SET_MODE, 0, 6).result == M.MAV_RESULT_DENIED  # no custom-mode flag
        assert c.command(M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_HOME_POSITION).result == M.MAV_RESULT_ACCEPTED
        home = c.recv("HOME_POSITION")
        assert abs(home.latitude - 455048000) < 10 and abs(home.altitude - 30000) < 10
        ack = c.command(M.MAV_CMD_GET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ODOMETRY)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        assert c.recv("MESSAGE_INTERVAL").interval_us == 33333
        assert loop.px.stats.unsupported_commands == 2


def test_offboard_refused_until_a_setpoint_stream_runs():
    with vehicle() as (c, loop):
        ack = c.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 6, 0)
        assert ack.result == M.MAV_RESULT_TEMPORARILY_REJECTED
        assert c.saw_text("Offboard")
        c.actuators([0.0] * 4)
        c.recv("HEARTBEAT")
        c.actuators([0.0] * 4)  # a stream: the last setpoint is fresh however long the heartbeat took
        ack = c.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 6, 0)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        assert c.recv("HEARTBEAT", cond=lambda m: m.custom_mode == OFFBOARD) is not None
        assert loop.px.mode_name() == "OFFBOARD"


def _stream_until(c, loop, done, timeout_s=3.0):
    """Send setpoints every 20 ms (a live stream, as the offboard process sends it) until ``done()``."""
    end = time.monotonic() + timeout_s
    while not done() and time.monotonic() < end:
        c.actuators([0.3] * 4)
        time.sleep(0.02)
        c.drain()
    return done()


def test_without_mav_fwdextsp_setpoints_are_dropped_and_give_no_offboard_signal():
    """PX4 <= v1.13 with MAV_FWDEXTSP = 0 drops SET_ACTUATOR_CONTROL_TARGET before anything sees it: no OFFBOARD
    (no setpoint stream), and switched off in OFFBOARD, the stream is lost (failsafe after COM_OF_LOSS_T)."""
    with vehicle(params={"MAV_FWDEXTSP": 0}) as (c, loop):
        st, px = loop.px.stats, loop.px
        assert _stream_until(c, loop, lambda: st.refused_not_forwarded >= 5)
        assert c.saw_text("MAV_FWDEXTSP=0")
        ack = c.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 6, 0)
        assert ack.result == M.MAV_RESULT_TEMPORARILY_REJECTED
        assert st.setpoints_applied == 0 and px.flight.setpoint is None and px.flight.outputs == [0.0] * 4
        c.send(M.MAVLink_param_set_message(1, 1, b"MAV_FWDEXTSP", 1, M.MAV_PARAM_TYPE_INT32))
        assert c.recv("PARAM_VALUE", cond=lambda m: m.param_id == "MAV_FWDEXTSP") is not None
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert _stream_until(c, loop, lambda: px.flight.setpoint is not None)
        assert c.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 6, 0).result == M.MAV_RESULT_ACCEPTED
        assert _stream_until(c, loop, lambda: st.setpoints_applied >= 5)
        assert px.mode_name() == "OFFBOARD" and st.failsafes == 0
        c.send(M.MAVLink_param_set_message(1, 1, b"MAV_FWDEXTSP", 0, M.MAV_PARAM_TYPE_INT32))
        assert c.recv("PARAM_VALUE", cond=lambda m: m.param_id == "MAV_FWDEXTSP" and m.param_value == 0) is not None
        applied = st.setpoints_applied
        assert _stream_until(c, loop, lambda: px.mode_name() != "OFFBOARD")  # COM_OF_LOSS_T = 1 s later
        assert st.failsafes == 1 and st.setpoints_applied == applied and c.saw_text("no offboard")


def _rate_from_stamps(msgs, attr, scale):
    t = [getattr(m, attr) * scale for m in msgs]
    return (len(t) - 1) / (t[-1] - t[0])


def test_stream_rates_settable_to_250_hz_and_odometry_frames():
    with vehicle() as (c, loop):
        for mid in (M.MAVLINK_MSG_ID_ODOMETRY, M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION, M.MAVLINK_MSG_ID_HIGHRES_IMU,
                    M.MAVLINK_MSG_ID_LOCAL_POSITION_NED, M.MAVLINK_MSG_ID_ATTITUDE,
                    M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT):
            assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, mid, 4000).result == M.MAV_RESULT_ACCEPTED
        got = {k: [] for k in ("ODOMETRY", "ATTITUDE_QUATERNION", "HIGHRES_IMU", "LOCAL_POSITION_NED", "ATTITUDE",
                               "GLOBAL_POSITION_INT")}
        c.recv("ODOMETRY")
        while min(len(v) for v in got.values()) < 150:
            m = c.recv(list(got))
            assert m is not None
            got[m.get_type()].append(m)
        assert _rate_from_stamps(got["ODOMETRY"], "time_usec", 1e-6) == pytest.approx(250, rel=0.02)
        assert _rate_from_stamps(got["HIGHRES_IMU"], "time_usec", 1e-6) == pytest.approx(250, rel=0.02)
        for k in ("ATTITUDE_QUATERNION", "LOCAL_POSITION_NED", "ATTITUDE", "GLOBAL_POSITION_INT"):
            assert _rate_from_stamps(got[k], "time_boot_ms", 1e-3) == pytest.approx(250, rel=0.02)
        od = got["ODOMETRY"][-1]
        assert od.frame_id == M.MAV_FRAME_LOCAL_NED and od.child_frame_id == M.MAV_FRAME_BODY_FRD
        assert abs(math.sqrt(sum(x * x for x in od.q)) - 1) < 1e-5
        assert abs(od.z) < 2.0 and abs(od.vx) < 1.0  # on the ground: estimate error only
        assert not math.isnan(od.pose_covariance[0])
        imu = got["HIGHRES_IMU"][-1]
        assert abs(imu.zacc + 9.81) < 1.0
        c.send(M.MAVLink_param_set_message(1, 1, b"MAV_ODOM_VFRAME", struct.unpack("<f", struct.pack("<i", 1))[0],
                                           M.MAV_PARAM_TYPE_INT32))
        assert c.recv("ODOMETRY", cond=lambda m: m.child_frame_id == M.MAV_FRAME_LOCAL_NED) is not None


def _param(c, name, timeout_s=5.0):
    return c.recv("PARAM_VALUE", timeout_s, cond=lambda m: m.param_id == name)


def test_parameter_protocol_list_read_set_bytewise_and_bad_values():
    with vehicle() as (c, loop):
        c.send(M.MAVLink_param_request_list_message(1, 1))
        seen = {}
        while True:
            m = c.recv("PARAM_VALUE", 3.0)
            if m is None:
                break
            seen[m.param_id] = m
            if len(seen) == m.param_count:
                break
        names = set(seen)
        assert {"COM_OF_LOSS_T", "COM_OBL_ACT", "COM_DISARM_PRFLT", "EST_DELAY", "EST_POS_NE_SD",
                "SIM_SENS_NOISE"} <= names
        assert len(seen) == next(iter(seen.values())).param_count
        assert seen["COM_OF_LOSS_T"].param_value == pytest.approx(1.0)
        assert seen["COM_DISARM_PRFLT"].param_value == pytest.approx(10.0)  # PX4 v1.13's defaults
        assert f2i(seen["COM_OBL_ACT"].param_value) == 0  # Land
        assert f2i(seen["MAV_TYPE"].param_value) == M.MAV_TYPE_QUADROTOR  # INT32 bytewise, as PX4
        c.send(M.MAVLink_param_request_read_message(1, 1, b"COM_OF_LOSS_T", -1))
        assert _param(c, "COM_OF_LOSS_T").param_value == pytest.approx(1.0)
        c.send(M.MAVLink_param_set_message(1, 1, b"COM_OF_LOSS_T", 0.5, M.MAV_PARAM_TYPE_REAL32))
        assert _param(c, "COM_OF_LOSS_T").param_value == pytest.approx(0.5)
        c.send(M.MAVLink_param_set_message(1, 1, b"COM_OBL_ACT", i2f(1), M.MAV_PARAM_TYPE_INT32))
        assert f2i(_param(c, "COM_OBL_ACT").param_value) == 1
        assert loop.px.params.get_int("COM_OBL_ACT") == 1
        c.send(M.MAVLink_param_set_message(1, 1, b"COM_OF_LOSS_T", -3.0, M.MAV_PARAM_TYPE_REAL32))
        assert _param(c, "COM_OF_LOSS_T").param_value == pytest.approx(0.5)  # refused: old value back
        c.send(M.MAVLink_param_set_message(1, 1, b"COM_OF_LOSS_T", float("nan"), M.MAV_PARAM_TYPE_REAL32))
        assert _param(c, "COM_OF_LOSS_T").param_value == pytest.approx(0.5)
        c.send(M.MAVLink_param_set_message(1, 1, b"NO_SUCH_PARAM", 1.0, M.MAV_PARAM_TYPE_REAL32))
        assert c.saw_text("NO_SUCH_PARAM")
        assert loop.px.stats.params_unknown == 1 and loop.px.stats.params_rejected == 2
        c.send(M.MAVLink_param_set_message(1, 1, b"EST_ERR_EN", i2f(0), M.MAV_PARAM_TYPE_INT32))
        assert f2i(_param(c, "EST_ERR_EN").param_value) == 0
        assert not loop.px.estimator.cfg.enabled


def test_software_pixhawk_over_a_serial_pty_answers_commands():
    import os
    import select
    import time

    master, slave = os.openpty()
    cfg = PlantConfig(airframe="quadrotor", seed=1)
    loop = build_software_pixhawk(Plant(cfg), cfg, mavlink_url=f"serial:{os.ttyname(slave)}:921600", gcs_url=None,
                                  lockstep=False, log=lambda s: None)
    mav = M.MAVLink(None, srcSystem=255, srcComponent=190)
    mav.robust_parsing = True
    got = {}
    try:
        with run_in_thread(loop):
            deadline = time.monotonic() + 20.0
            sent = False
            while time.monotonic() < deadline and not ("HEARTBEAT" in got and "COMMAND_ACK" in got):
                if "HEARTBEAT" in got and not sent:
                    os.write(master, M.MAVLink_command_long_message(
                        1, 1, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0).pack(mav))
                    sent = True
                if select.select([master], [], [], 0.2)[0]:
                    for m in mav.parse_buffer(os.read(master, 65536)) or []:
                        got[m.get_type()] = m
    finally:
        for link in loop.links:
            link.close()
        os.close(master)
        os.close(slave)
    assert got["HEARTBEAT"].autopilot == M.MAV_AUTOPILOT_PX4
    assert got["COMMAND_ACK"].result == M.MAV_RESULT_ACCEPTED and loop.px.armed
    assert "ATTITUDE" in got and "ODOMETRY" in got
