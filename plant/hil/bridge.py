"""The PX4 HIL exchange: the plant as PX4's simulator (issue 3 §3).

One bridge, whoever is on the other side — PX4 SITL over TCP, a Pixhawk in HITL over serial, or our
software Pixhawk in-process (:class:`mavio.InProcessLink`). Per exchange it

1. steps the physics ``steps_per_exchange`` times (the HIL period ``dt``, 4 ms by default as
   px4-jsbsim-bridge; 1 ms for the software Pixhawk),
2. sends HIL_GPS when the GPS produced a fix during the period, HIL_STATE_QUATERNION (truth) only once the
   peer asked for it with SET_MESSAGE_INTERVAL (PX4 SITL asks for 200 Hz; interval 0 = 200 Hz) or
   REQUEST_MESSAGE — never unasked: a Pixhawk in HITL takes it as its own attitude and position, and PX4's
   handler rescales the accelerometer HIL_SENSOR feeds (jMAVSim does not send it by default either);
   other commands are answered UNSUPPORTED — then HIL_SENSOR
   (``id`` 0, ``time_usec`` = simulation time, ``fields_updated`` = the OR of the sensor updates
   during the period, bits as PX4's simulator_mavlink reads them: accel 0x7, gyro 0x38, mag 0x1C0,
   abs_pressure 0x200, diff_pressure 0x400, pressure_alt 0x800, temperature 0x1000),
3. in lockstep — the peer's last HIL_ACTUATOR_CONTROLS had ``flags`` bit 0 — waits for the next
   HIL_ACTUATOR_CONTROLS (bounded: a timeout is logged and counted and the simulation goes on).

HIL_ACTUATOR_CONTROLS ``controls[i]`` is PX4 output channel i+1; the channel map sends it to the
plant output of that function (PX4 output-function order, e.g. Motor1..Motor4), reversed when the map
names it ``-Servo1`` (PX4 takes a positive servo command to give a positive moment; a model whose
surfaces are the other way round is reversed at this boundary, as px4-jsbsim-bridge does for JSBSim's).
On a serial link the bridge also sends a HEARTBEAT at 1 Hz (PX4's USB autostart can wait for one). Motors are clamped
to [0, 1], servos to [-1, 1], NaN becomes 0 (idle/neutral), each counted. ``mode`` bit 128
(MAV_MODE_FLAG_SAFETY_ARMED) arms; disarmed means the plant holds its actuators idle. On a serial
link (HITL) ``flags`` is PX4's motor-channel bitmask, not a lockstep flag, so lockstep is disabled.
"""

from __future__ import annotations

import math
import select
import time
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

from mavio.codec import constructor
from mavio.fields import to_i16 as _i16, to_u16 as _u16

ARMED_FLAG = mavlink.MAV_MODE_FLAG_SAFETY_ARMED  # 128
LOCKSTEP_FLAG = mavlink.HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP  # 1
G0_M_S2 = 9.80665
HIL_STATE_ID = mavlink.MAVLINK_MSG_ID_HIL_STATE_QUATERNION
HIL_SENSOR_ID = mavlink.MAVLINK_MSG_ID_HIL_SENSOR
HIL_GPS_ID = mavlink.MAVLINK_MSG_ID_HIL_GPS
DEFAULT_STATE_INTERVAL_US = 5000  # 200 Hz: what SET_MESSAGE_INTERVAL with interval 0 restores
_hil_sensor = constructor(mavlink.MAVLink_hil_sensor_message)
_hil_state = constructor(mavlink.MAVLink_hil_state_quaternion_message)
_hil_gps = constructor(mavlink.MAVLink_hil_gps_message)


class ChannelMap:
    """HIL channel i -> plant output, by PX4 output function name (``Motor1``, ``Servo2``, ...)."""

    def __init__(self, output_names, channels=None):
        self.output_names = tuple(output_names)
        channels = tuple(channels) if channels else self.output_names
        names = [c[1:] if c.startswith("-") else c for c in channels]
        unknown = [c for c in names if c and c not in self.output_names]
        if unknown:
            raise ValueError(f"channel map names {unknown} not among the plant outputs {self.output_names}")
        self.is_motor = [n.startswith("Motor") for n in self.output_names]
        reversed_motors = [c for c in channels if c.startswith("-") and self.is_motor[self.output_names.index(c[1:])]]
        if reversed_motors:
            raise ValueError(f"channel map reverses motors {reversed_motors}: only servos can be reversed")
        self.channels = channels
        self.index = [self.output_names.index(c) if c else None for c in names]
        self.sign = [-1.0 if c.startswith("-") else 1.0 for c in channels]
        self._plan = [(ch, dst, self.sign[ch]) + self.limits(dst) for ch, dst in enumerate(self.index) if dst is not None]

    def limits(self, out: int) -> tuple[float, float]:
        return (0.0, 1.0) if self.is_motor[out] else (-1.0, 1.0)

    def to_outputs(self, controls, counters: "HilStats | None" = None) -> list[float]:
        """Controls in channel order -> values in plant output order, clamped; NaN -> 0."""
        out = [0.0] * len(self.output_names)
        n = len(controls)
        for ch, dst, sign, lo, hi in self._plan:
            if ch >= n:
                continue
            v = sign * float(controls[ch])
            if not lo <= v <= hi:  # also true for NaN
                if v != v or v in (math.inf, -math.inf):
                    if counters is not None:
                        counters.nan_controls += 1
                    v = 0.0
                else:
                    if counters is not None:
                        counters.clamped_controls += 1
                    v = lo if v < lo else hi
            out[dst] = v
        return out


@dataclass
class HilStats:
    exchanges: int = 0  # HIL periods stepped
    sensor_msgs: int = 0  # HIL_SENSOR sent
    gps_msgs: int = 0  # HIL_GPS sent
    state_msgs: int = 0  # HIL_STATE_QUATERNION sent
    actuator_msgs: int = 0  # HIL_ACTUATOR_CONTROLS received
    lockstep_timeouts: int = 0
    nan_controls: int = 0
    clamped_controls: int = 0
    other_msgs: int = 0


class HilBridge:
    """Plant + sensors <-> HIL messages on one link (``send``/``poll``/``fileno`` interface)."""

    def __init__(self, plant, link, *, steps_per_exchange: int = 4, channels=None,
                 state_interval_us: int = -1, allow_lockstep: bool = True,
                 lockstep_timeout_s: float = 1.0, heartbeat_s: float = 0.0, log=print):
        if steps_per_exchange < 1:
            raise ValueError("steps_per_exchange must be >= 1")
        self.plant, self.link, self.log = plant, link, log
        self.steps = int(steps_per_exchange)
        self.map = ChannelMap(plant.output_names, channels)
        self.state_interval_us = state_interval_us
        self.allow_lockstep = allow_lockstep
        self.lockstep_timeout_s = lockstep_timeout_s
        self.lockstep = False
        self.actuators_seen = False
        self.armed = False
        self.outputs = [0.0] * len(self.map.output_names)
        self.stats = HilStats()
        self.peer_heartbeat = False
        self._fresh_actuators = False
        self._next_state_us = 0
        self._home = None
        self.heartbeat_s = heartbeat_s  # > 0: our own HEARTBEAT this often (serial HITL)
        self._next_heartbeat = 0.0
        if hasattr(link, "handler"):
            link.handler = self.handle  # in-process: the peer's answers arrive synchronously
        self.plant.set_actuators(self.outputs, False)

    # ------------------------------------------------------------- inbound
    def handle(self, msg) -> None:
        mid = msg.get_msgId()
        if mid == mavlink.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS:
            self._on_actuators(msg)
        elif mid == mavlink.MAVLINK_MSG_ID_HEARTBEAT:
            self.peer_heartbeat = True
        elif mid == mavlink.MAVLINK_MSG_ID_COMMAND_LONG:
            result, send_state = mavlink.MAV_RESULT_UNSUPPORTED, False
            if msg.command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL and int(msg.param1) == HIL_STATE_ID:
                iv = msg.param2
                self.state_interval_us = (DEFAULT_STATE_INTERVAL_US if iv == 0 else
                                          -1 if iv < 0 else max(1, int(iv)))
                self._next_state_us = self.plant.time_us
                result = mavlink.MAV_RESULT_ACCEPTED
            elif msg.command == mavlink.MAV_CMD_REQUEST_MESSAGE and int(msg.param1) == HIL_STATE_ID:
                result, send_state = mavlink.MAV_RESULT_ACCEPTED, True
            self.link.send(mavlink.MAVLink_command_ack_message(msg.command, result, 0, 0,
                                                               msg.get_srcSystem(), msg.get_srcComponent()))
            if send_state:
                self.link.send(self.state_message(self.plant.time_us))
        else:
            self.stats.other_msgs += 1

    def restart(self) -> None:
        """A new peer (PX4 restarted and reconnected): the plant back to its initial state — a vehicle at
        home, not wherever the last run left it — and the exchange as on first contact (no lockstep, no
        actuators, ground truth only once asked for again)."""
        self.plant.reset()
        self.lockstep = self.actuators_seen = self.armed = self._fresh_actuators = False
        self.outputs = [0.0] * len(self.map.output_names)
        self.plant.set_actuators(self.outputs, False)
        self.state_interval_us, self._next_state_us = -1, 0

    def _on_actuators(self, msg) -> None:
        self.stats.actuator_msgs += 1
        self.armed = bool(msg.mode & ARMED_FLAG)
        self.lockstep = self.allow_lockstep and bool(msg.flags & LOCKSTEP_FLAG)
        self.outputs = self.map.to_outputs(msg.controls, self.stats)
        self.plant.set_actuators(self.outputs if self.armed else [0.0] * len(self.outputs), self.armed)
        self.actuators_seen = True
        self._fresh_actuators = True

    def poll(self) -> None:
        for msg in self.link.poll():
            self.handle(msg)

    # ------------------------------------------------------------ exchange
    def exchange(self) -> None:
        """One HIL period: physics, GPS/state/sensor messages, and in lockstep the wait for actuators."""
        plant = self.plant
        for _ in range(self.steps):
            plant.step()
        s = plant.pop_sensors()  # bits and newest GPS fix of everything since the previous exchange
        fields, gps = s.fields_updated, s.gps
        t = plant.time_us
        self.stats.exchanges += 1
        if gps is not None:
            self.link.send(_hil_gps(
                t, gps.fix_type, gps.lat_e7, gps.lon_e7, gps.alt_mm, _u16(gps.eph_cm), _u16(gps.epv_cm),
                _u16(gps.vel_cm_s), _i16(gps.vel_n_cm_s), _i16(gps.vel_e_cm_s), _i16(gps.vel_d_cm_s),
                _u16(gps.cog_cdeg), gps.satellites, 0, 0))
            self.stats.gps_msgs += 1
        if self.state_interval_us > 0 and t >= self._next_state_us:
            self._next_state_us = t + self.state_interval_us - (t - self._next_state_us) % self.state_interval_us
            self.link.send(self.state_message(t))
            self.stats.state_msgs += 1
        if self.heartbeat_s > 0.0 and time.monotonic() >= self._next_heartbeat:
            self._next_heartbeat = time.monotonic() + self.heartbeat_s
            self.link.send(mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_GENERIC, mavlink.MAV_AUTOPILOT_INVALID,
                                                             0, 0, mavlink.MAV_STATE_ACTIVE, 3))
        a, g, m = s.accel_b_m_s2, s.gyro_b_rad_s, s.mag_b_gauss
        self._fresh_actuators = False
        self.link.send(_hil_sensor(
            t, a[0], a[1], a[2], g[0], g[1], g[2], m[0], m[1], m[2], s.abs_pressure_hpa,
            s.diff_pressure_hpa, s.pressure_alt_m, s.temperature_c, fields, 0))
        self.stats.sensor_msgs += 1
        if self.lockstep:
            self._wait_actuators()
        else:
            self.poll()

    def state_message(self, t_us: int):
        q, w, lat, lon, alt, v, acc, airspeed = self.plant.hil_state()
        k = 1000.0 / G0_M_S2
        tas = _u16(airspeed * 100.0)
        return _hil_state(
            t_us, list(q), w[0], w[1], w[2], round(lat * 1e7), round(lon * 1e7), round(alt * 1000.0),
            _i16(v[0] * 100.0), _i16(v[1] * 100.0), _i16(v[2] * 100.0), tas, tas,
            _i16(acc[0] * k), _i16(acc[1] * k), _i16(acc[2] * k))

    def _wait_actuators(self) -> None:
        self.poll()
        if self._fresh_actuators:
            return
        fd = self.link.fileno()
        deadline = time.monotonic() + self.lockstep_timeout_s
        transport = getattr(self.link, "transport", None)
        while not self._fresh_actuators:
            if transport is not None and not transport.connected:
                return  # the peer left; run_hil waits for the next one
            remaining = deadline - time.monotonic()
            if fd is None or remaining <= 0:
                self.stats.lockstep_timeouts += 1
                self.log(f"HIL lockstep: no HIL_ACTUATOR_CONTROLS within {self.lockstep_timeout_s:.2f} s "
                         f"at t={self.plant.time_us / 1e6:.3f} s (timeout {self.stats.lockstep_timeouts})")
                return
            select.select([fd], [], [], remaining)
            self.poll()
            fd = self.link.fileno()  # a TCP peer may have reconnected


def run_hil(bridge: HilBridge, stop, period_s: float, status=None, status_every_s: float = 1.0,
            restart_on_reconnect: bool = True) -> None:
    """Serve a HIL peer until ``stop()`` is true: wait for it to connect, then exchange — in lockstep
    when the peer asks for it, otherwise paced to the wall clock (``period_s`` per exchange).
    ``status(bridge)`` is called every ``status_every_s``. A peer that disconnects leaves lockstep; a peer
    that connects after another one starts a new run (``bridge.restart``) unless ``restart_on_reconnect``
    is off."""
    transport = getattr(bridge.link, "transport", None)
    stats = getattr(transport, "stats", None)
    connects = getattr(stats, "connects", 0)
    next_wall = next_status = time.monotonic()
    while not stop():
        if stats is not None and stats.connects != connects:
            if connects and restart_on_reconnect:
                bridge.restart()
                bridge.log(f"HIL: a new peer connected ({getattr(transport, 'peer', '')}): the plant starts over")
            connects = stats.connects
        now = time.monotonic()
        if status is not None and now >= next_status:
            status(bridge)
            next_status = now + status_every_s
        if transport is not None and not transport.connected:
            bridge.lockstep = bridge.actuators_seen = False
            select.select([bridge.link.fileno()], [], [], 0.2)
            bridge.poll()
            next_wall = time.monotonic()
            continue
        if bridge.lockstep:
            bridge.exchange()
            next_wall = time.monotonic()
            continue
        if now >= next_wall:
            bridge.exchange()
            next_wall += period_s
            if now - next_wall > 0.5:  # far behind (machine busy): do not try to catch up
                next_wall = now
        else:
            select.select([bridge.link.fileno()], [], [], next_wall - now)
            bridge.poll()
