"""The session against a PX4-like MAVLink peer over real loopback UDP: connect, streams, commands, offboard."""

import socket
import time

import pytest
from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

from unicontrol_offboard.link import (
    CommandDenied,
    CommandTimeout,
    ConfirmationTimeout,
    Session,
    StreamError,
    VehicleTimeout,
)

from .conftest import TEST_RATE_HZ, vehicle_pair
from .fake_vehicle import FakeVehicle, UdpIO

ODOMETRY, ATT_Q, LPN = 331, 31, 32
STREAMS_100HZ = {ODOMETRY: TEST_RATE_HZ, ATT_Q: TEST_RATE_HZ, LPN: TEST_RATE_HZ}
ROTATED = dict(p=(10.0, 20.0, -5.0), v_ned=(1.0, 2.0, 3.0), v_body=(2.0, 3.0, 1.0), q=(0.5, 0.5, 0.5, 0.5),
               omega=(0.1, -0.2, 0.3))  # yaw 90° then roll 90°: see test_state.py for the hand derivation


def until(predicate, timeout_s=3.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.01)
    return predicate()


def test_connect_locks_and_sends_our_heartbeat(connected):
    session, vehicle = connected
    session.pump(0.05)  # the session is single-threaded: its timers run when it is pumped
    assert (session.vehicle.system_id, session.vehicle.component_id) == (1, 1)
    assert session.vehicle.mode == "POSCTL" and not session.vehicle.armed
    assert until(lambda: vehicle.received_of("HEARTBEAT"))
    hb = vehicle.received_of("HEARTBEAT")[0]
    assert (hb.type, hb.autopilot) == (mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID)
    assert (hb.get_srcSystem(), hb.get_srcComponent()) == (245, mavlink.MAV_COMP_ID_ONBOARD_COMPUTER)


def test_locks_onto_the_autopilot_component_not_a_camera_of_the_same_system():
    session = Session.open("udp://127.0.0.1:0")
    port = session.transport.local_address[1]
    cam = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # system 1's camera, autopilot field filled in
    cam_mav = mavlink.MAVLink(None, 1, mavlink.MAV_COMP_ID_CAMERA)
    cam.sendto(mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_CAMERA, mavlink.MAV_AUTOPILOT_GENERIC, 0, 0, 4, 3)
               .pack(cam_mav), ("127.0.0.1", port))
    with pytest.raises(VehicleTimeout):
        session.connect(timeout_s=0.3)
    assert session.stats.foreign_frames == 1 and session.vehicle.system_id is None
    session.close()
    cam.close()
    with vehicle_pair() as (session, vehicle):  # the autopilot (component 1) is taken at once
        session.connect(timeout_s=5.0)
        assert (session.vehicle.system_id, session.vehicle.component_id) == (1, 1)


def test_heartbeat_timeout_names_the_url():
    session = Session.open("udp://127.0.0.1:0")
    port = session.transport.local_address[1]
    gcs = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # a ground station is not a vehicle
    gcs_mav = mavlink.MAVLink(None, 255, 190)
    gcs.sendto(mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 4, 3)
               .pack(gcs_mav), ("127.0.0.1", port))
    with pytest.raises(VehicleTimeout) as err:
        session.connect(timeout_s=0.3)
    assert f"127.0.0.1:{port}" in str(err.value) and "udp://127.0.0.1:0" in str(err.value)
    assert session.stats.foreign_frames == 1
    session.close()
    gcs.close()


def test_other_systems_are_ignored():
    with vehicle_pair(default_rates=STREAMS_100HZ) as (session, vehicle):
        session.connect(timeout_s=5.0)
        other_state = dict(ROTATED, p=(99.0, 99.0, 99.0))
        port = session.transport.local_address[1]
        other = FakeVehicle(UdpIO(("127.0.0.1", port)), system_id=2, default_rates={ODOMETRY: 100.0},
                            state=other_state)
        relayed = other.frame(other.odometry())
        with other:  # from another address: dropped by the transport (its partner is the vehicle)
            assert until(lambda: session.pump(0.01) or session.transport.stats.foreign_datagrams > 20)
            seen = set()
            for _ in range(20):
                ev = session.wait_state(1.0)
                seen.add(ev.state.p_i)
        assert seen == {(1.0, 2.0, -3.0)}
        assert session.vehicle.system_id == 1
        for _ in range(5):  # from the vehicle's own address (a radio relaying two systems): dropped by the session
            vehicle.send_raw(relayed)
        assert until(lambda: _pumped(session).stats.foreign_frames >= 5)


def _pumped(session, reads=50):
    for _ in range(reads):
        session.pump(0.0)
    return session


def test_request_streams_frees_the_link_first_then_asks_for_odometry_alone(connected):
    session, vehicle = connected
    report = session.request_streams(TEST_RATE_HZ, check_s=0.4)
    assert vehicle.intervals[ODOMETRY] == pytest.approx(0.01)
    assert vehicle.intervals[mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE] == pytest.approx(0.5)
    assert report["streams"]["ODOMETRY"]["count"] >= 3
    assert report["streams"]["ODOMETRY"]["rate_hz"] > 0.5 * TEST_RATE_HZ
    assert report["driver"] == "odometry" and session.state_driver == "odometry"
    # the streams the session never reads are stopped before anything is asked for or measured (on a serial
    # link PX4 slows every stream when the asked-for ones do not fit); ATTITUDE_QUATERNION and
    # LOCAL_POSITION_NED, not needed with ODOMETRY, are never asked for and stopped at the end
    unused = ["ATTITUDE", "HIGHRES_IMU", "GLOBAL_POSITION_INT", "VFR_HUD"]
    assert report["trimmed"] == unused + ["ATTITUDE_QUATERNION", "LOCAL_POSITION_NED"]
    assert ATT_Q not in vehicle.intervals and LPN not in vehicle.intervals
    intervals = [(mavlink.mavlink_map[int(m.param1)].msgname, m.param2) for m in vehicle.received_of("COMMAND_LONG")
                 if m.command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL]
    assert intervals[:4] == [(n, -1) for n in unused]  # interval -1: disabled, first
    assert [n for n, iv in intervals if iv > 0] == ["EXTENDED_SYS_STATE", "ODOMETRY"]
    assert ODOMETRY in vehicle.intervals


def test_a_px4_that_streams_odometry_at_half_the_rate_asked_is_accepted():
    """PX4's EKF2 publishes odometry at most every 10 ms: a 200 Hz request gets 100 Hz, and flies at that."""
    with vehicle_pair(max_rates={ODOMETRY: TEST_RATE_HZ / 2}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        report = session.request_streams(TEST_RATE_HZ, check_s=0.5)
        assert report["driver"] == "odometry"
        assert 0.45 * TEST_RATE_HZ <= report["streams"]["ODOMETRY"]["rate_hz"] <= 0.55 * TEST_RATE_HZ


def test_trimming_keeps_a_requested_highres_imu():
    with vehicle_pair(default_rates={mavlink.MAVLINK_MSG_ID_ATTITUDE: 100.0}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        report = session.request_streams(TEST_RATE_HZ, imu=True, check_s=0.3)
        assert "HIGHRES_IMU" not in report["trimmed"] and "ATTITUDE" in report["trimmed"]
        assert mavlink.MAVLINK_MSG_ID_HIGHRES_IMU in vehicle.intervals
        assert mavlink.MAVLINK_MSG_ID_ATTITUDE not in vehicle.intervals  # its default stream is off


def test_missing_streams_raise_stream_error():
    with vehicle_pair(behaviour={mavlink.MAV_CMD_SET_MESSAGE_INTERVAL: "unsupported"}) as (session, _):
        session.connect(timeout_s=5.0)
        with pytest.raises(StreamError) as err:
            session.request_streams(TEST_RATE_HZ, check_s=0.2)
        msg = str(err.value)
        assert "ODOMETRY 0 msgs" in msg and "MAV_RESULT_UNSUPPORTED" in msg
        assert err.value.report["refused"]


def test_attitude_fallback_when_odometry_is_refused():
    with vehicle_pair(refuse_streams={ODOMETRY}, state=ROTATED) as (session, vehicle):
        session.connect(timeout_s=5.0)
        report = session.request_streams(TEST_RATE_HZ, check_s=0.3)
        assert report["driver"] == "attitude" and "ODOMETRY" in report["refused"]
        ev = session.wait_state(1.0)
        assert ev.source == "ATTITUDE_QUATERNION"
        assert ev.state.v_b == pytest.approx((2.0, 3.0, 1.0), abs=1e-6)


@pytest.mark.parametrize("child", [mavlink.MAV_FRAME_BODY_FRD, mavlink.MAV_FRAME_LOCAL_NED])
def test_odometry_child_frame_end_to_end(child):
    with vehicle_pair(child_frame_id=child, state=ROTATED, default_rates={ODOMETRY: 100.0}) as (session, _):
        session.connect(timeout_s=5.0)
        ev = session.wait_state(2.0)
        assert ev.source == "ODOMETRY"
        assert ev.state.v_b == pytest.approx((2.0, 3.0, 1.0), abs=1e-6)
        assert ev.state.q == pytest.approx((0.5, 0.5, 0.5, 0.5))
        assert ev.state.omega_b == pytest.approx((0.1, -0.2, 0.3))


def test_command_denied_is_typed():
    with vehicle_pair(behaviour={400: "deny"}) as (session, _):
        session.connect(timeout_s=5.0)
        with pytest.raises(CommandDenied) as err:
            session.arm()
        assert err.value.command == 400 and err.value.result == mavlink.MAV_RESULT_DENIED
        assert err.value.result_name == "MAV_RESULT_DENIED"
        assert "MAV_CMD_COMPONENT_ARM_DISARM" in str(err.value)


def test_refusal_carries_what_the_vehicle_said_and_long_texts_are_reassembled():
    reason = "Arming denied: Preflight Fail: Accel Sensor 0 missing, check the calibration and the wiring"
    assert len(reason) > 50  # two chunks
    with vehicle_pair(behaviour={400: "deny"}, deny_texts={400: reason}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        heard = []
        session.on_statustext = heard.append
        vehicle.statustext("Takeoff detected", mavlink.MAV_SEVERITY_INFO)
        assert until(lambda: session.pump(0.01) or heard)
        with pytest.raises(CommandDenied) as err:
            session.arm()
        assert err.value.vehicle_says == (reason,)  # the text after the ack, within the grace window, whole
        assert f"the vehicle says: {reason}" in str(err.value) and err.value.hint == ""
        assert [(e.severity_name, e.text) for e in heard] == [("INFO", "Takeoff detected"), ("CRITICAL", reason)]
        assert [e.text for e in session.vehicle_texts] == ["Takeoff detected", reason]
        assert session.stats.statustexts_in == 2


def test_leaving_offboard_lands_when_the_vehicle_refuses_hold():
    """PX4 refuses AUTO.LOITER without a global position (indoors): leave to AUTO.LAND instead."""
    with vehicle_pair(deny_modes={(4, 3)}, deny_texts={176: "No global position"}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        session.request_streams(TEST_RATE_HZ, check_s=0.2)
        session.arm()
        session.start_offboard([0.0] * 8, prestream_s=0.1, prestream_count=3)
        assert session.vehicle.mode == "OFFBOARD"
        session.leave_offboard()
        assert session.vehicle.mode == "AUTO.LAND"
        sets = [(int(m.param2), int(m.param3)) for m in vehicle.received_of("COMMAND_LONG")
                if m.command == mavlink.MAV_CMD_DO_SET_MODE]
        assert sets[-2:] == [(4, 3), (4, 6)]


def test_offboard_refusal_names_what_to_check():
    with vehicle_pair(behaviour={176: "deny"}) as (session, _):
        session.connect(timeout_s=5.0)
        with pytest.raises(CommandDenied) as err:
            session.set_mode(6)
        assert "MAV_FWDEXTSP=1" in err.value.hint and "v1.14" in err.value.hint
        assert err.value.hint in str(err.value)
        with pytest.raises(CommandDenied) as err:
            session.set_mode(4, 3)  # Hold refused: no OFFBOARD advice
        assert err.value.hint == ""


def test_silent_vehicle_gives_command_timeout_after_retries():
    with vehicle_pair(behaviour={400: "silent"}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        with pytest.raises(CommandTimeout) as err:
            session.arm(timeout_s=0.1, retries=2)
        assert err.value.attempts == 3
        assert until(lambda: len(vehicle.commands) >= 3)
        assert [c for c in vehicle.commands if c[0] == 400] == [(400, 0), (400, 1), (400, 2)]


def test_lost_command_is_retransmitted_with_confirmation():
    with vehicle_pair(behaviour={400: "drop_first"}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        session.arm(timeout_s=0.2)
        assert session.vehicle.armed
        assert [c for c in vehicle.commands if c[0] == 400] == [(400, 0), (400, 1)]
        assert session.stats.command_retries == 1


def test_in_progress_waits_without_resending():
    with vehicle_pair(behaviour={mavlink.MAV_CMD_SET_MESSAGE_INTERVAL: "in_progress"}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        session.set_message_interval(ODOMETRY, 50.0, timeout_s=0.05)  # IN_PROGRESS after ~0 s, ACCEPTED at 0.2 s
        assert vehicle.intervals[ODOMETRY] == pytest.approx(0.02)
        assert vehicle.commands == [(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0)]


def test_full_offboard_life_cycle(tmp_path):
    tlog = tmp_path / "flight.tlog"
    with vehicle_pair(session_kwargs=dict(tlog=str(tlog))) as (session, vehicle):
        session.connect(timeout_s=5.0)
        session.request_streams(TEST_RATE_HZ, check_s=0.3)
        session.hold_setpoint([0.0] * 4)
        session.arm()
        session.start_offboard([0.1] * 4, prestream_s=0.2)
        assert session.vehicle.mode == "OFFBOARD" and session.vehicle.armed
        session.hold_setpoint(None)
        for _ in range(20):
            ev = session.wait_state(1.0)
            sent_ns = session.send_actuators([0.5, 0.5, 0.5, 0.5])
            assert sent_ns > ev.arrival_ns
        session.close()  # leave offboard -> AUTO.LOITER, landed -> disarm
        assert session.close_errors == []
        assert vehicle.custom_mode == (4 << 16) | (3 << 24) and not vehicle.armed
        # setpoints were streaming before OFFBOARD was requested
        with vehicle.lock:
            kinds = [m.get_type() if m.get_type() != "COMMAND_LONG" else m.command for m in vehicle.received]
        first_mode = kinds.index(mavlink.MAV_CMD_DO_SET_MODE)
        assert kinds[:first_mode].count("SET_ACTUATOR_CONTROL_TARGET") >= 3
    log = mavutil.mavlink_connection(str(tlog))
    types = []
    while (m := log.recv_match()) is not None:
        types.append(m.get_type())
    assert types.count("SET_ACTUATOR_CONTROL_TARGET") >= 20 and "ODOMETRY" in types and "COMMAND_ACK" in types


def test_mode_not_shown_in_heartbeat_raises_confirmation_timeout():
    with vehicle_pair(apply_modes=False) as (session, _):
        session.connect(timeout_s=5.0)
        with pytest.raises(ConfirmationTimeout, match="mode OFFBOARD was accepted"):
            session.start_offboard([0.0] * 4, prestream_s=0.05, confirm_timeout_s=0.3)


def test_close_in_air_leaves_offboard_but_stays_armed():
    with vehicle_pair(landed_state=mavlink.MAV_LANDED_STATE_IN_AIR,
                      default_rates={mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 20.0}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        session.arm()
        session.start_offboard([0.0] * 4, prestream_s=0.05)
        assert until(lambda: session.pump(0.01) or session.vehicle.landed_state == 2)
        session.close()
        assert vehicle.armed and (vehicle.custom_mode >> 16) & 0xFF == 4


def test_close_disarm_flag_forces_disarm():
    with vehicle_pair(landed_state=mavlink.MAV_LANDED_STATE_IN_AIR) as (session, vehicle):
        session.connect(timeout_s=5.0)
        session.arm()
        session.close(disarm=True)
        assert not vehicle.armed


def test_actuator_message_contents():
    with vehicle_pair(default_rates={ODOMETRY: 50.0},
                      session_kwargs=dict(safe_controls=(-1.0,) * 8)) as (session, vehicle):
        session.connect(timeout_s=5.0)
        ev = session.wait_state(2.0)
        session.send_actuators([0.5, float("nan"), 2.0, -0.25])
        assert until(lambda: vehicle.received_of("SET_ACTUATOR_CONTROL_TARGET"))
        m = vehicle.received_of("SET_ACTUATOR_CONTROL_TARGET")[0]
        assert list(m.controls) == [0.5, -1.0, 1.0, -0.25, 0.0, 0.0, 0.0, 0.0]
        assert (m.group_mlx, m.target_system, m.target_component) == (0, 1, 1)
        assert m.time_usec == ev.time_us
        assert session.stats.controls_nonfinite == 1 and session.stats.controls_clipped == 1
        with pytest.raises(ValueError):
            session.send_actuators([0.0] * 9)


def test_bad_frames_on_the_wire_are_counted_and_dropped():
    with vehicle_pair(default_rates={ODOMETRY: 50.0}) as (session, vehicle):
        session.connect(timeout_s=5.0)
        good = vehicle.frame(vehicle.odometry())
        bad_crc = bytearray(good)
        bad_crc[-2] ^= 0x55
        unknown = bytearray(vehicle.frame(vehicle.heartbeat()))
        unknown[7:10] = b"\x34\x12\x00"
        vehicle.send_raw(bytes(bad_crc))
        vehicle.send_raw(good[:30])  # truncated datagram
        vehicle.send_raw(b"\x00noise\x01")
        vehicle.send_raw(bytes(unknown))
        vehicle.send_raw(good)
        assert until(lambda: session.pump(0.01) or session.stats.unknown_ids >= 1)
        assert session.stats.bad_frames >= 3 and session.stats.crc_errors >= 1
        assert session.stats.truncated_frames >= 1 and session.stats.junk_bytes >= 7
        assert session.wait_state(1.0) is not None  # still working


def test_wait_state_times_out_with_none(connected):
    session, _ = connected
    assert session.wait_state(0.1) is None


def test_keyboard_interrupt_still_leaves_offboard_and_closes_tlog(tmp_path):
    tlog = tmp_path / "k.tlog"
    session = Session.open("udp://127.0.0.1:0", tlog=str(tlog))
    vehicle = FakeVehicle(UdpIO(("127.0.0.1", session.transport.local_address[1]))).start()
    try:
        with pytest.raises(KeyboardInterrupt):
            with session:
                session.connect(timeout_s=5.0)
                session.arm()
                session.start_offboard([0.0] * 4, prestream_s=0.05)
                raise KeyboardInterrupt
        assert session.closed and session.transport.closed
        assert (vehicle.custom_mode >> 16) & 0xFF == 4  # left OFFBOARD for AUTO.LOITER
        log = mavutil.mavlink_connection(str(tlog))
        n_modes = 0
        while (m := log.recv_match(type="COMMAND_LONG")) is not None:
            n_modes += m.command == mavlink.MAV_CMD_DO_SET_MODE
        assert n_modes >= 2  # OFFBOARD, then AUTO.LOITER, both in the flushed log
    finally:
        vehicle.stop()


def test_keepalive_thread_keeps_heartbeat_and_setpoints():
    with vehicle_pair(session_kwargs=dict(heartbeat_period_s=0.1)) as (session, vehicle):
        session.connect(timeout_s=5.0)
        _keepalive(session, vehicle)


def _keepalive(session, vehicle):
    session.hold_setpoint([0.2] * 4, rate_hz=20.0)
    n0 = len(vehicle.received_of("SET_ACTUATOR_CONTROL_TARGET"))
    h0 = len(vehicle.received_of("HEARTBEAT"))
    with session.keepalive():
        time.sleep(0.5)  # the caller blocks (a prompt, say): the helper thread keeps the link alive
    assert until(lambda: len(vehicle.received_of("SET_ACTUATOR_CONTROL_TARGET")) - n0 >= 2)
    assert len(vehicle.received_of("HEARTBEAT")) - h0 >= 2


def test_control_clock_advances_one_period_per_answered_state():
    """A lockstep simulator steps by the difference of consecutive stamps: one control period per state,
    the same stamp for a repeated (held) setpoint."""
    with vehicle_pair(default_rates={ODOMETRY: 100.0}, session_kwargs=dict(control_rate_hz=200.0)) as (s, v):
        s.connect(timeout_s=5.0)
        first = s.wait_state(2.0)
        s.send_actuators([0.1])
        s.send_actuators([0.1])  # a repeat answers no new state
        s.wait_state(2.0)
        s.send_actuators([0.2])
        s.send_actuators([0.3], time_usec=42)  # an explicit stamp wins
        assert until(lambda: len(v.received_of("SET_ACTUATOR_CONTROL_TARGET")) == 4)
        stamps = [m.time_usec for m in v.received_of("SET_ACTUATOR_CONTROL_TARGET")]
        assert stamps == [first.time_us, first.time_us, first.time_us + 5000, 42]


def test_highres_imu_stream_is_requested_and_checked(connected):
    session, vehicle = connected
    report = session.request_streams(TEST_RATE_HZ, imu=True, check_s=0.3)
    assert report["streams"]["HIGHRES_IMU"]["count"] >= 3
    assert vehicle.intervals[mavlink.MAVLINK_MSG_ID_HIGHRES_IMU] == pytest.approx(0.01)
    assert session.wait_state(1.0).source == "ODOMETRY"  # HIGHRES_IMU (field "id" = 0) is not a HEARTBEAT
    assert session.vehicle.mode == "POSCTL"


def test_held_setpoint_answers_each_new_vehicle_time_once():
    """Inside the session's waits a held setpoint answers every new state — but a state repeated at the same
    vehicle time (a lockstep simulator streaming its frozen first step) is not a new step: answering it
    would step the simulation twice (and make a flight depend on the machine's speed)."""
    with vehicle_pair(default_rates={ODOMETRY: 100.0}) as (s, v):
        s.connect(timeout_s=5.0)
        v.now_us = lambda: 123_456  # the vehicle clock stands still; the stream goes on
        s.stream_setpoints([0.1] * 4, duration_s=0.1, rate_hz=0.5)  # answers the first 123 456 µs state
        assert until(lambda: len(v.received_of("SET_ACTUATOR_CONTROL_TARGET")) >= 2)
        time.sleep(0.05)
        n0, states0 = len(v.received_of("SET_ACTUATOR_CONTROL_TARGET")), s.stats.states
        s.stream_setpoints([0.1] * 4, duration_s=0.4, rate_hz=0.5)  # wall-clock keep-alive: never, here
        time.sleep(0.05)
        frozen = len(v.received_of("SET_ACTUATOR_CONTROL_TARGET")) - n0
        assert s.stats.states - states0 >= 20  # ~40 repeated states arrived...
        assert frozen == 1  # ...and only stream_setpoints' own first send went out: none answered them
        t = [200_000]

        def ticking():
            t[0] += 10_000
            return t[0]

        v.now_us = ticking  # the clock moves again: every new state is answered
        s.stream_setpoints([0.1] * 4, duration_s=0.3, rate_hz=0.5)
        assert len(v.received_of("SET_ACTUATOR_CONTROL_TARGET")) - n0 - frozen >= 15
        s.hold_setpoint(None)
