"""What the DDS link publishes, read by a PX4-side participant (px4dds.endpoints.px4_side) and checked at PX4's
byte offsets (tests/px4dds/msg_fields): one OffboardControlMode flag, the tilt-wing's 8 motors + 2 servos in
their slots with NaN only in unused slots, never a motor < 0, NaN/out-of-range replaced and counted; with
--output wrench thrust + torque and no ActuatorMotors."""

import math
import struct
import time

import pytest

from px4dds.config import open_participant
from px4dds.endpoints import px4_side
from px4dds.types.sets import MESSAGE_SETS
from tests.px4dds.msg_fields import layout
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.link.dds import DdsLink

from .conftest import peer

NAN = float("nan")


def _collect(reader, n=1, timeout_s=5.0):
    out, end = [], time.monotonic() + timeout_s
    while len(out) < n and time.monotonic() < end:
        out += [s for s in reader.take(N=64) if s.sample_info.valid_data]
        time.sleep(0.005)
    return out


def _field(sample, message, name):
    offsets, _ = layout(message)
    data = sample.serialize()[4:]  # after the CDR encapsulation header
    for fname, elem, count, off in offsets:
        if fname == name:
            fmt = {"float32": "f", "bool": "?", "uint64": "Q", "uint16": "H"}[elem] * count
            return list(struct.unpack_from("<" + fmt, data, off))
    raise KeyError(name)


def test_tilt_wing_direct_actuators_on_the_wire():
    tw = load_airframe("tilt_wing")
    with peer("1.16", "--used", "8") as p:
        spy = px4_side(open_participant(p.domain), MESSAGE_SETS["1.16"], None, reader_depth=64)
        with DdsLink(f"dds://{p.domain}", tw, control_rate_hz=100) as link:
            link.connect(timeout_s=10)
            assert link.max_controls == 10
            ev = link.wait_state(2.0)
            for r in spy.readers.values():
                r.take(N=256)
            u = [0.1, 0.2, -0.5, NAN, 1.7, 0.6, 0.7, 0.8, 0.25, NAN]
            link.send_actuators(u)
            assert (link.stats.controls_nonfinite, link.stats.controls_clipped) == (2, 2)
            motors = _collect(spy.readers["actuator_motors"])[-1]
            servos = _collect(spy.readers["actuator_servos"])[-1]
            ocm = _collect(spy.readers["offboard_control_mode"])[-1]
            thrust = _collect(spy.readers["vehicle_thrust_setpoint"])[-1]
        p.stop()
    m = _field(motors, "ActuatorMotors", "control")
    assert m[:8] == pytest.approx([0.1, 0.2, 0.0, 0.0, 1.0, 0.6, 0.7, 0.8]) and all(math.isnan(x) for x in m[8:])
    assert min(m[:8]) >= 0.0
    s = _field(servos, "ActuatorServos8", "control")
    assert s[:2] == pytest.approx([0.25, 0.0]) and all(math.isnan(x) for x in s[2:])
    flags = [_field(ocm, "OffboardControlMode", f)[0] for f in
             ("position", "velocity", "acceleration", "attitude", "body_rate", "thrust_and_torque", "direct_actuator")]
    assert flags == [False] * 6 + [True]
    assert _field(motors, "ActuatorMotors", "timestamp_sample") == [ev.time_us]
    assert _field(thrust, "VehicleThrustSetpoint", "xyz")[2] < 0.0


def test_wrench_output_publishes_thrust_and_torque_only(quad):
    with peer("1.16") as p:
        spy = px4_side(open_participant(p.domain), MESSAGE_SETS["1.16"], None, reader_depth=64)
        with DdsLink(f"dds://{p.domain}", quad, output="wrench") as link:
            link.connect(timeout_s=10)
            link.wait_state(2.0)
            for r in spy.readers.values():
                r.take(N=256)
            link.send_actuators([0.6, 0.6, 0.5, 0.5])
            torque = _collect(spy.readers["vehicle_torque_setpoint"])[-1]
            thrust = _collect(spy.readers["vehicle_thrust_setpoint"])[-1]
            ocm = _collect(spy.readers["offboard_control_mode"])[-1]
            time.sleep(0.1)
            assert spy.readers["actuator_motors"].take(N=8) == []
        p.stop()
    assert ocm.thrust_and_torque and not ocm.direct_actuator
    assert thrust.xyz[2] < 0.0 and abs(torque.xyz[0]) < 1e-6 and abs(torque.xyz[1]) < 1e-6
    assert torque.xyz[2] != 0.0  # motors 1 and 2 (same spin) faster: yaw only
