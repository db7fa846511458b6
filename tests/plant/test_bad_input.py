"""Bad input to the software Pixhawk: broken and truncated frames, garbage, unknown messages, wrong
target, bad actuator values and actuator messages in the wrong state — each dropped or refused,
counted, announced where PX4 would, and the vehicle keeps answering."""

from __future__ import annotations

import struct

import pytest

from pymavlink.dialects.v20 import common as mavlink
from pymavlink.generator.mavcrc import x25crc

from tests.plant.mav_peer import MavClient
from tests.plant.test_pixhawk import vehicle

M = mavlink
CUSTOM = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED


def _raw(c: MavClient, data: bytes) -> None:
    c.conn.write(data)


def _frame(c: MavClient, msg) -> bytes:
    return msg.pack(c.mav)


def _arm_frame(c, target=1):
    return _frame(c, M.MAVLink_command_long_message(target, 1, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0))


def _still_answers(c) -> None:
    ack = c.command(M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    assert ack is not None and ack.result == M.MAV_RESULT_ACCEPTED


def test_broken_truncated_garbage_and_unknown_frames_are_counted_and_dropped():
    with vehicle() as (c, loop):
        stats = loop.links[0].stats
        before = stats.frames_in
        good = _arm_frame(c)
        bad = bytearray(good)
        bad[12] ^= 0x55  # payload byte: CRC no longer matches
        _raw(c, bytes(bad))
        # a truncated long frame followed by a whole one in the same datagram (resync finds the second),
        # and a truncated frame at the end of a datagram
        long_frame = _frame(c, M.MAVLink_param_set_message(1, 1, b"COM_OF_LOSS_T", 0.8, M.MAV_PARAM_TYPE_REAL32))
        hb = _frame(c, M.MAVLink_heartbeat_message(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3))
        _raw(c, long_frame[:9] + hb)
        _raw(c, hb + long_frame[:20])
        _raw(c, b"\x00garbage\xfd\x01\x02" + bytes(range(256)) + hb)
        # a MAVLink 2 frame with an id nobody knows (valid framing)
        hdr = struct.pack("<BBBBBBBHB", 0xFD, 3, 0, 0, 9, 255, 190, 0xEA60, 0)
        crc = x25crc(hdr[1:] + b"abc")
        crc.accumulate(bytes((0,)))
        _raw(c, hdr + b"abc" + struct.pack("<H", crc.crc))
        # a MAVLink 1 frame is still understood
        _raw(c, M.MAVLink_heartbeat_message(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3).pack(c.mav, force_mavlink1=True))
        _still_answers(c)
        assert not loop.px.armed, "the corrupted arm command must not have armed the vehicle"
        assert stats.crc_errors >= 1 and stats.truncated_frames >= 1 and stats.unknown_ids >= 1
        assert stats.junk_bytes > 0 and stats.bad_frames >= 4  # four corruption episodes at least
        assert stats.frames_in - before == 5  # every whole frame survived: 4 HEARTBEATs (3 v2, 1 v1), the command
        assert loop.px.params["COM_OF_LOSS_T"] == 1.0  # the truncated PARAM_SET did nothing
        sys_status = c.recv("SYS_STATUS", 5.0, cond=lambda m: m.errors_comm > 0)
        assert sys_status is not None  # the count is visible to the peer


def test_wrong_target_is_dropped_and_counted():
    with vehicle() as (c, loop):
        _raw(c, _arm_frame(c, target=42))
        c.actuators([0.5] * 4, target=(42, 1))
        c.actuators([0.5] * 4, target=(1, 99))
        _still_answers(c)
        assert not loop.px.armed
        assert loop.px.stats.wrong_target == 3
        assert loop.px.stats.setpoints == 0


def test_bad_actuator_values_and_wrong_state_are_refused_announced_and_counted():
    with vehicle() as (c, loop):
        st = loop.px.stats
        c.actuators([0.5] * 4)  # disarmed
        assert c.saw_text("disarmed")
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        c.actuators([0.5] * 4)  # armed but MANUAL
        assert c.saw_text("not OFFBOARD")
        c.actuators([float("nan"), 0.5, 0.5, 0.5])
        assert c.saw_text("NaN")
        c.actuators([2.0, 0.5, 0.5, 0.5])
        assert c.saw_text("outside")
        c.actuators([0.5] * 4, group=1)
        assert c.saw_text("group")
        _still_answers(c)
        assert st.refused_disarmed == 1 and st.refused_not_offboard == 1
        assert st.rejected_nan == 1 and st.rejected_range == 1 and st.bad_group == 1
        assert loop.px.flight.outputs == [0.0] * 4, "nothing reached the motors"
        assert c.command(M.MAV_CMD_DO_SET_MODE, CUSTOM, 6, 0).result == M.MAV_RESULT_ACCEPTED
        c.actuators([-0.5, 0.3, 0.3, 0.3])  # negative motor command: clamped to 0 and counted
        c.recv("HEARTBEAT")
        assert st.clamped == 1 and st.setpoints_applied == 1
        assert loop.bridge.outputs[0] == 0.0 and loop.bridge.outputs[1] == pytest.approx(0.3)
        c.actuators([float("inf"), 0.3, 0.3, 0.3])  # rejected: the last good setpoint stays
        _still_answers(c)
        assert loop.bridge.outputs[1] == pytest.approx(0.3) and st.rejected_nan == 2


def test_commands_with_nan_or_infinite_whole_number_parameters_are_refused_not_fatal():
    nan, inf = float("nan"), float("inf")
    with vehicle() as (c, loop):
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, nan).result == M.MAV_RESULT_UNSUPPORTED
        assert c.command(M.MAV_CMD_DO_SET_MODE, nan, 6).result == M.MAV_RESULT_DENIED
        assert c.command(M.MAV_CMD_DO_SET_MODE, CUSTOM, inf, 0).result == M.MAV_RESULT_DENIED
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, nan, 5000).result == M.MAV_RESULT_FAILED
        assert c.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ODOMETRY, nan).result == M.MAV_RESULT_FAILED
        assert c.command(M.MAV_CMD_GET_MESSAGE_INTERVAL, -inf).result == M.MAV_RESULT_DENIED
        assert c.command(M.MAV_CMD_REQUEST_MESSAGE, nan).result == M.MAV_RESULT_DENIED
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 0, nan).result == M.MAV_RESULT_ACCEPTED  # landed: no force
        _still_answers(c)
        assert not loop.px.armed and loop.px.stats.commands == 10
