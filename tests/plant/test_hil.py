"""The PX4 HIL exchange over a real TCP socket, against a peer that behaves as PX4's simulator_mavlink
(connects as client, HEARTBEAT, SET_MESSAGE_INTERVAL for HIL_STATE_QUATERNION, lockstep actuators)."""

from __future__ import annotations

import math
import threading
import time

import pytest
from pymavlink.dialects.v20 import common as mavlink

from mavio import Endpoint, InProcessLink
from plant.hil.bridge import ChannelMap, HilBridge, run_hil
from plant.physics.model import Plant, PlantConfig
from tests.plant.mav_peer import Px4SimClient, isa_pressure_hpa, norm

HOME_ALT = 30.0
ACCEL, GYRO, MAG, BARO = 0x7, 0x38, 0x1C0, 0x200 | 0x800 | 0x1000


class HilServer:
    """The plant's HIL side (bridge + run_hil) in a background thread on a free TCP port."""

    def __init__(self, airframe="quadrotor", steps=4, lockstep_timeout_s=1.0, initial="ground", noise=True):
        self.plant = Plant(PlantConfig(airframe=airframe, seed=3, initial=initial, home_alt_m=HOME_ALT,
                                       sensor_noise=noise))
        self.logs: list[str] = []
        self.bridge = HilBridge(self.plant, Endpoint.open("tcpin:127.0.0.1:0", 1, 51),
                                steps_per_exchange=steps, lockstep_timeout_s=lockstep_timeout_s,
                                log=self.logs.append)
        self.port = self.bridge.link.transport.local_address[1]
        self._stop = threading.Event()
        self._th = threading.Thread(target=run_hil, args=(self.bridge, self._stop.is_set, steps * 1e-3), daemon=True)

    def __enter__(self):
        self._th.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._th.join(timeout=20)
        self.bridge.link.close()
        assert not self._th.is_alive()


def _lockstep_run(peer, n, controls=(0.0, 0.0, 0.0, 0.0), armed=False, others=None):
    """Answer n HIL_SENSOR messages; returns them."""
    sensors = []
    for _ in range(n):
        s = peer.recv_sensor(timeout_s=10.0, collect=others)
        assert s is not None, "no HIL_SENSOR"
        sensors.append(s)
        peer.actuators(controls, armed=armed, lockstep=True, t_us=s.time_usec)
    return sensors


def test_lockstep_exchange_at_rest_time_fields_and_units():
    with HilServer() as srv:
        peer = Px4SimClient(srv.port)
        peer.hello(state_interval_us=5000)
        others: list = []
        first = peer.recv_sensor(timeout_s=10.0, collect=others)  # before lockstep: real time
        peer.actuators([0.0] * 4, armed=False, lockstep=True, t_us=first.time_usec)
        sensors = _lockstep_run(peer, 500, others=others)  # 2 s of simulation at dt = 4 ms
        peer.close()
    t = [s.time_usec for s in sensors]
    assert all(b - a == 4000 for a, b in zip(t, t[1:])), "time_usec must advance by dt per HIL_SENSOR"
    assert all(s.id == 0 for s in sensors)
    assert all(s.fields_updated & (ACCEL | GYRO) == ACCEL | GYRO for s in sensors)
    assert any(s.fields_updated & MAG == MAG for s in sensors)
    assert any(s.fields_updated & BARO == BARO for s in sensors)
    assert not any(s.fields_updated & 0x80000000 for s in sensors)
    acc = [sum(s.xacc for s in sensors) / len(sensors), sum(s.yacc for s in sensors) / len(sensors),
           sum(s.zacc for s in sensors) / len(sensors)]
    # FRD specific force; the tolerance is 3 sigma of the IMU turn-on bias (0.196 m/s^2, plant/sensors/models.py)
    assert abs(acc[0]) < 0.6 and abs(acc[1]) < 0.6 and abs(acc[2] + 9.81) < 0.6
    assert max(abs(s.xgyro) + abs(s.ygyro) + abs(s.zgyro) for s in sensors) < 0.5
    assert 0.25 < norm((sensors[-1].xmag, sensors[-1].ymag, sensors[-1].zmag)) < 0.7  # gauss
    p = sum(s.abs_pressure for s in sensors) / len(sensors)
    assert abs(p - isa_pressure_hpa(HOME_ALT)) < 0.5  # hPa, ISA at the home altitude
    assert abs(sensors[-1].pressure_alt - HOME_ALT) < 3.0
    assert -20 < sensors[-1].temperature < 40
    gps = [m for m in others if m.get_type() == "HIL_GPS"]
    span_s = (t[-1] - t[0]) * 1e-6
    assert len(gps) >= 5 * span_s - 1, "HIL_GPS at >= 5 Hz"
    g = gps[-1]
    assert g.fix_type == 3 and g.satellites_visible >= 6
    assert abs(g.lat - 455048000) < 500 and abs(g.lon + 735772000) < 700  # degE7: ~5 m, GPS error ~1.2 m sigma
    assert abs(g.alt - HOME_ALT * 1000) < 3000  # mm
    states = [m for m in others if m.get_type() == "HIL_STATE_QUATERNION"]
    assert abs(len(states) - span_s * 200) <= 3, "HIL_STATE_QUATERNION at the requested 200 Hz"
    st = states[-1]
    assert abs(norm(st.attitude_quaternion) - 1.0) < 1e-4
    assert abs(st.alt - HOME_ALT * 1000) < 500
    acks = [m for m in others if m.get_type() == "COMMAND_ACK"]
    assert acks and acks[0].result == 0


def test_armed_full_throttle_climbs_and_disarmed_stays_idle():
    with HilServer() as srv:
        peer = Px4SimClient(srv.port)
        peer.hello()
        peer.recv_sensor(timeout_s=10.0)
        peer.actuators([1.0] * 4, armed=False)  # disarmed: outputs must stay idle
        _lockstep_run(peer, 250, controls=[1.0] * 4, armed=False)
        alt_disarmed = srv.plant.truth.alt_msl_m
        _lockstep_run(peer, 250, controls=[1.0] * 4, armed=True)  # 1 s at full throttle
        alt_armed = srv.plant.truth.alt_msl_m
        # read before the peer leaves: a disconnect resets the bridge's lockstep (run_hil); every actuator
        # message of the armed run carried armed + lockstep, so these are settled here whatever the timing
        armed, lockstep = srv.bridge.armed, srv.bridge.lockstep
        peer.close()
    assert abs(alt_disarmed - HOME_ALT) < 0.2
    assert alt_armed - HOME_ALT > 1.0
    assert armed and lockstep


def test_channel_map_nan_and_range_are_clamped_and_counted():
    with HilServer() as srv:
        peer = Px4SimClient(srv.port)
        peer.hello()
        peer.recv_sensor(timeout_s=10.0)
        peer.actuators([float("nan"), 2.0, -0.5, 0.25], armed=True)
        peer.recv_sensor(timeout_s=10.0)
        peer.close()
    st = srv.bridge.stats
    assert st.nan_controls >= 1 and st.clamped_controls >= 2
    assert srv.bridge.outputs == [0.0, 1.0, 0.0, 0.25]


def test_lockstep_timeout_is_bounded_logged_and_the_simulation_goes_on():
    with HilServer(lockstep_timeout_s=0.2) as srv:
        peer = Px4SimClient(srv.port)
        peer.hello()
        s0 = peer.recv_sensor(timeout_s=10.0)
        peer.actuators([0.0] * 4, lockstep=True)
        # lockstep from the exchange that takes this message on: do not answer. Until then (a loaded machine)
        # sensors still come at the real-time pace; s2 is the first one after the bounded wait, s1 the one before
        s1, t1 = peer.recv_sensor(timeout_s=10.0), time.monotonic()
        while (s2 := peer.recv_sensor(timeout_s=5.0)) is not None and time.monotonic() - t1 < 0.15:
            s1, t1 = s2, time.monotonic()
        peer.close()
    assert s2 is not None and s2.time_usec - s1.time_usec == 4000
    assert srv.bridge.stats.lockstep_timeouts >= 1
    assert any("lockstep" in line for line in srv.logs)
    assert s0.time_usec < s1.time_usec


def test_hil_state_quaternion_interval_follows_set_message_interval():
    with HilServer() as srv:
        peer = Px4SimClient(srv.port)
        peer.hello(state_interval_us=20_000)  # 50 Hz
        others: list = []
        first = peer.recv_sensor(timeout_s=10.0)
        peer.actuators([0.0] * 4, t_us=first.time_usec)
        sensors = _lockstep_run(peer, 250, others=others)  # 1 s
        n50 = sum(m.get_type() == "HIL_STATE_QUATERNION" for m in others)
        peer.send(mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                       mavlink.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, -1,
                                                       0, 0, 0, 0, 0))
        others.clear()
        _lockstep_run(peer, 50, others=others)
        _lockstep_run(peer, 250, others=(later := []))
        peer.send(mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_REQUEST_MESSAGE, 0,
                                                       mavlink.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, 0, 0, 0, 0, 0, 0))
        peer.send(mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_DO_SET_SERVO, 0, 1, 1500, 0, 0, 0, 0, 0))
        _lockstep_run(peer, 5, others=(asked := []))
        peer.close()
    acks = {m.command: m.result for m in asked if m.get_type() == "COMMAND_ACK"}
    assert acks == {mavlink.MAV_CMD_REQUEST_MESSAGE: 0, mavlink.MAV_CMD_DO_SET_SERVO: mavlink.MAV_RESULT_UNSUPPORTED}
    assert sum(m.get_type() == "HIL_STATE_QUATERNION" for m in asked) == 1
    assert abs(n50 - 50) <= 2
    assert not any(m.get_type() == "HIL_STATE_QUATERNION" for m in later), "-1 stops the stream"


def test_ground_truth_is_sent_only_when_the_peer_asks():
    """A Pixhawk in HITL never asks for HIL_STATE_QUATERNION, and takes it, unasked, as its own state (its
    handler also rescales the accelerometer HIL_SENSOR feeds): the plant sends none until asked."""
    with HilServer() as srv:
        peer = Px4SimClient(srv.port)
        peer.send(mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_PX4, 0, 0, 0, 3))
        first = peer.recv_sensor(timeout_s=10.0)
        peer.actuators([0.0] * 4, t_us=first.time_usec)
        _lockstep_run(peer, 100, others=(unasked := []))
        peer.send(mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                       mavlink.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, 0, 0, 0, 0, 0, 0))
        _lockstep_run(peer, 5, others=[])
        _lockstep_run(peer, 250, others=(asked := []))  # 1 s at the default (interval 0) 200 Hz
        peer.close()
    assert not any(m.get_type() == "HIL_STATE_QUATERNION" for m in unasked)
    assert abs(sum(m.get_type() == "HIL_STATE_QUATERNION" for m in asked) - 200) <= 3


def test_channel_map_reverses_servos_and_refuses_to_reverse_a_motor():
    m = ChannelMap(("Motor1", "Servo1", "Servo2"), ["Motor1", "-Servo1", "Servo2"])
    assert m.to_outputs([0.5, 0.3, 0.3]) == [0.5, -0.3, 0.3]
    with pytest.raises(ValueError, match="only servos"):
        ChannelMap(("Motor1", "Servo1"), ["-Motor1", "Servo1"])


def test_fixed_wing_default_channels_give_the_moments_px4_expects():
    """PX4 takes a positive servo command to mean a positive moment: roll right, nose up, nose right. Our
    model's surfaces are the other way round (pixhawk/surface[i]/sign = -1), so `--mode hil` reverses them by
    default: each channel, trimmed +0.15, turns the aircraft the positive way about its axis."""
    from plant.cli import hil_channels

    plant0 = Plant(PlantConfig(airframe="agile_fixed_wing", seed=3, initial="air:30:9", sensor_noise=False))
    channels = hil_channels(plant0)
    assert channels == ["Motor1", "-Servo1", "-Servo2", "-Servo3"]
    assert hil_channels(Plant(PlantConfig(airframe="quadrotor", seed=3))) == ["Motor1", "Motor2", "Motor3", "Motor4"]
    sign = [-1.0 if c.startswith("-") else 1.0 for c in channels]
    trim = [s * u for s, u in zip(sign, plant0.trim.controls)]  # the trim as PX4 would command it

    def rates_after(controls, t_s=0.15):
        plant = Plant(PlantConfig(airframe="agile_fixed_wing", seed=3, initial="air:30:9", sensor_noise=False))
        end, _ = InProcessLink.pair()
        bridge = HilBridge(plant, end, steps_per_exchange=4, channels=channels, allow_lockstep=False)
        bridge.handle(mavlink.MAVLink_hil_actuator_controls_message(0, list(controls) + [0.0] * 12, 128, 0))
        for _ in range(int(t_s / 0.004)):
            bridge.exchange()
        return plant.hil_state()[1]  # body rates p, q, r

    base = rates_after(trim)
    for ch, axis in ((1, 0), (2, 1), (3, 2)):  # aileron -> roll, elevator -> pitch, rudder -> yaw
        cmd = list(trim)
        cmd[ch] += 0.15
        assert rates_after(cmd)[axis] - base[axis] > 0.05, (channels[ch], axis)


def test_a_serial_bridge_sends_its_own_heartbeat_once_a_second():
    """PX4's USB autostart can wait for a HEARTBEAT before it starts MAVLink (HITL over serial)."""

    plant = Plant(PlantConfig(airframe="quadrotor", seed=3))
    end, px4 = InProcessLink.pair()
    bridge = HilBridge(plant, end, steps_per_exchange=4, allow_lockstep=False, heartbeat_s=1.0)
    for _ in range(10):
        bridge.exchange()
    beats = [m for m in px4.poll() if m.get_type() == "HEARTBEAT"]
    assert len(beats) == 1 and beats[0].autopilot == mavlink.MAV_AUTOPILOT_INVALID  # a simulator, not a vehicle
    quiet = HilBridge(Plant(PlantConfig(airframe="quadrotor", seed=3)), (e2 := InProcessLink.pair())[0],
                      allow_lockstep=False)
    quiet.exchange()
    assert not any(m.get_type() == "HEARTBEAT" for m in e2[1].poll())  # TCP/SITL: none (PX4 needs none)


def test_a_reconnecting_px4_finds_the_plant_back_at_its_start():
    """PX4 SITL restarted: the new run starts at home, at rest, at t = 0 — not where the last one crashed."""
    with HilServer() as srv:
        peer = Px4SimClient(srv.port)
        peer.hello()
        first = peer.recv_sensor(timeout_s=10.0)
        peer.actuators([1.0] * 4, armed=True, lockstep=True, t_us=first.time_usec)
        climbed = _lockstep_run(peer, 250, controls=(1.0,) * 4, armed=True)[-1]  # 1 s at full throttle
        peer.close()
        assert climbed.time_usec > 900_000 and climbed.pressure_alt > first.pressure_alt + 2.0
        again = Px4SimClient(srv.port)
        again.hello()
        restart = again.recv_sensor(timeout_s=10.0)
        again.close()
    assert restart.time_usec <= first.time_usec + 8000  # simulation time starts over
    assert abs(restart.pressure_alt - first.pressure_alt) < 0.5 and not srv.bridge.armed
    assert any("starts over" in line for line in srv.logs)
