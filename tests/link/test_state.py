"""ODOMETRY / ATTITUDE_QUATERNION / LOCAL_POSITION_NED → State, with the frames read from each message.

The rotated test vehicle: yaw 90° then roll 90°, q = (½, ½, ½, ½). By hand: the nose points East, the right
wing Down and the belly North, so a NED velocity (1, 2, 3) is (2, 3, 1) in body FRD.
"""

import math

import pytest
from pymavlink.dialects.v20 import common as mavlink

from unicontrol_offboard.link import StateAssembler

Q = (0.5, 0.5, 0.5, 0.5)
V_NED = (1.0, 2.0, 3.0)
V_BODY = (2.0, 3.0, 1.0)
OMEGA = (0.1, -0.2, 0.3)
NAN21 = [float("nan")] + [0.0] * 20


def odometry(child, v, frame=mavlink.MAV_FRAME_LOCAL_NED, q=Q, t_us=1_234_567):
    return mavlink.MAVLink_odometry_message(t_us, frame, child, 10.0, 20.0, -5.0, list(q), *v, *OMEGA,
                                            NAN21, NAN21, 0, 0, 0)


def close(a, b, tol=1e-6):
    return all(abs(x - y) < tol for x, y in zip(a, b))


@pytest.mark.parametrize("child, v", [
    (mavlink.MAV_FRAME_BODY_FRD, V_BODY),         # PX4 <= v1.13
    (mavlink.MAV_FRAME_LOCAL_NED, V_NED),         # PX4 >= v1.14
    (mavlink.MAV_FRAME_BODY_OFFSET_NED, V_BODY),  # "same as BODY_FRD"
    (mavlink.MAV_FRAME_LOCAL_FRD, V_NED),
    (13, (2.0, -3.0, -1.0)),                      # BODY_FLU (reserved id 13)
])
def test_same_body_velocity_whatever_the_child_frame(child, v):
    a = StateAssembler()
    s = a.feed(odometry(child, v))
    assert close(s.v_b, V_BODY), (child, s.v_b)
    assert close(s.q, Q) and s.p_i == (10.0, 20.0, -5.0)
    assert s.time_s == pytest.approx(1.234567)
    if child != 13:
        assert close(s.omega_b, OMEGA)


def test_child_frame_read_on_every_message():
    a = StateAssembler()
    s1 = a.feed(odometry(mavlink.MAV_FRAME_BODY_FRD, V_BODY))
    s2 = a.feed(odometry(mavlink.MAV_FRAME_LOCAL_NED, V_NED))
    s3 = a.feed(odometry(mavlink.MAV_FRAME_BODY_FRD, V_BODY))
    assert close(s1.v_b, s2.v_b) and close(s2.v_b, s3.v_b)


def test_unnormalised_q_is_normalised():
    s = StateAssembler().feed(odometry(mavlink.MAV_FRAME_LOCAL_NED, V_NED, q=(1.0, 1.0, 1.0, 1.0)))
    assert close(s.q, Q) and close(s.v_b, V_BODY)


@pytest.mark.parametrize("frame, child", [
    (mavlink.MAV_FRAME_LOCAL_ENU, mavlink.MAV_FRAME_BODY_FRD),
    (mavlink.MAV_FRAME_LOCAL_NED, mavlink.MAV_FRAME_LOCAL_ENU),
    (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_BODY_FRD),
])
def test_unsupported_frames_dropped_and_counted(frame, child):
    a = StateAssembler()
    assert a.feed(odometry(child, V_NED, frame=frame)) is None
    assert a.unsupported_frames == 1


def test_nan_state_is_passed_on_and_counted():
    a = StateAssembler()
    s = a.feed(odometry(mavlink.MAV_FRAME_LOCAL_NED, (float("nan"), 0.0, 0.0)))
    assert s is not None  # delivered, not dropped: the runner's NaN failsafe must see it
    assert any(math.isnan(x) for x in s.v_b)
    assert a.nonfinite == 1


def att_q(t_ms=500):
    return mavlink.MAVLink_attitude_quaternion_message(t_ms, *Q, *OMEGA, [0, 0, 0, 0])


def lpn(t_ms=495):
    return mavlink.MAVLink_local_position_ned_message(t_ms, 10.0, 20.0, -5.0, *V_NED)


def test_attitude_and_local_position_make_a_state_without_odometry():
    a = StateAssembler()
    assert a.feed(att_q()) is None and a.incomplete == 1  # no position yet
    assert a.feed(lpn()) is None  # LOCAL_POSITION_NED fills in, never completes
    s = a.feed(att_q(510))
    assert close(s.v_b, V_BODY) and close(s.q, Q) and close(s.omega_b, OMEGA)
    assert s.p_i == (10.0, 20.0, -5.0) and s.time_s == pytest.approx(0.51)
    assert a.driver is None  # auto: still waiting to see whether ODOMETRY comes


def test_odometry_takes_over_as_driver():
    a = StateAssembler()
    a.feed(lpn())
    assert a.feed(att_q()) is not None
    assert a.feed(odometry(mavlink.MAV_FRAME_BODY_FRD, V_BODY)) is not None
    assert a.driver == "odometry"
    assert a.feed(att_q()) is None  # now only ODOMETRY completes states


def test_forced_attitude_source_ignores_odometry():
    a = StateAssembler("attitude")
    a.feed(lpn())
    assert a.feed(odometry(mavlink.MAV_FRAME_BODY_FRD, V_BODY)) is None
    assert a.feed(att_q()) is not None


def test_bad_source_name():
    with pytest.raises(ValueError, match="odometry"):
        StateAssembler("imu")
