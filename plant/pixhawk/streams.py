"""Telemetry streams of the software Pixhawk: per-link intervals on simulation time, and the message
builders (what PX4's mavlink module sends, from our estimate and the HIL sensor data). The service that sends
them on each link is :class:`plant.pixhawk.telemetry.Telemetry`.

Each link has its own intervals (PX4: per MAVLink instance), set with MAV_CMD_SET_MESSAGE_INTERVAL
(511). Intervals are whole microseconds of simulation time, at least one physics step (so up to
1 kHz); ``0`` restores the default, ``-1`` stops the stream. Defaults follow PX4's ONBOARD mode for
the offboard link and NORMAL mode for the ground-station link (../shared/PX4-NOTES.md).

ODOMETRY: ``frame_id`` MAV_FRAME_LOCAL_NED (position NED from the local origin, q_nb body FRD->NED);
``child_frame_id`` MAV_FRAME_BODY_FRD with the velocity in body FRD (PX4 ≤ v1.13, which always sends it so),
or MAV_FRAME_LOCAL_NED with the velocity in NED when the parameter MAV_ODOM_VFRAME = 1 (what PX4 ≥ v1.14 can
send). Rates are body
FRD. ``time_usec`` is the time of the truth sample the estimate stands for (PX4's timestamp_sample).
Covariances carry the estimator's configured variances on their diagonals.

A builder is ``b_NAME(src, now_us, est) -> message | None``: ``src`` is what it reads the vehicle from
(:class:`plant.pixhawk.telemetry.StreamSource`: its commander, flight stack, HIL sensors, estimator, parameters,
home, counters), ``est`` the estimate at ``now_us`` (None if there is none and the message does not need one).
"""

from __future__ import annotations

import math

from pymavlink.dialects.v20 import common as mavlink

from mavio.codec import constructor
from mavio.fields import to_i16 as _i16
from plant.pixhawk.mav_modes import base_mode, custom_mode, system_status

M = mavlink
_odometry = constructor(M.MAVLink_odometry_message)
HEARTBEAT, SYS_STATUS, GPS_RAW_INT, SCALED_PRESSURE = 0, 1, 24, 29
ATTITUDE, ATTITUDE_QUATERNION, LOCAL_POSITION_NED, GLOBAL_POSITION_INT = 30, 31, 32, 33
VFR_HUD, HIGHRES_IMU, HOME_POSITION, EXTENDED_SYS_STATE = 74, 105, 242, 245
ODOMETRY, ACTUATOR_OUTPUT_STATUS, AUTOPILOT_VERSION = 331, 375, 148

ONBOARD_DEFAULT_HZ = {
    HEARTBEAT: 1, SYS_STATUS: 5, GPS_RAW_INT: 5, ATTITUDE: 100, ATTITUDE_QUATERNION: 50,
    LOCAL_POSITION_NED: 30, GLOBAL_POSITION_INT: 50, VFR_HUD: 10, HIGHRES_IMU: 50,
    HOME_POSITION: 0.5, EXTENDED_SYS_STATE: 5, ODOMETRY: 30, ACTUATOR_OUTPUT_STATUS: 0, SCALED_PRESSURE: 0,
}
GCS_DEFAULT_HZ = {
    HEARTBEAT: 1, SYS_STATUS: 1, GPS_RAW_INT: 1, ATTITUDE: 20, ATTITUDE_QUATERNION: 10,
    LOCAL_POSITION_NED: 1, GLOBAL_POSITION_INT: 5, VFR_HUD: 4, HIGHRES_IMU: 0,
    HOME_POSITION: 0.5, EXTENDED_SYS_STATE: 1, ODOMETRY: 0, ACTUATOR_OUTPUT_STATUS: 0, SCALED_PRESSURE: 1,
}
STREAMABLE = frozenset(ONBOARD_DEFAULT_HZ)

_SENSORS = (M.MAV_SYS_STATUS_SENSOR_3D_GYRO | M.MAV_SYS_STATUS_SENSOR_3D_ACCEL | M.MAV_SYS_STATUS_SENSOR_3D_MAG
            | M.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | M.MAV_SYS_STATUS_SENSOR_GPS
            | M.MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL | M.MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
            | M.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS | M.MAV_SYS_STATUS_AHRS | M.MAV_SYS_STATUS_PREARM_CHECK)


def _hz_to_us(hz: float) -> int:
    return int(round(1e6 / hz)) if hz > 0 else -1



class StreamSet:
    """Intervals and due times of the streams of one link (all times in µs of simulation time)."""

    def __init__(self, default_hz: dict[int, float], min_interval_us: int = 1000):
        self.default_us = {k: _hz_to_us(v) for k, v in default_hz.items()}
        self.interval_us = dict(self.default_us)
        self.min_interval_us = min_interval_us
        self.next_us = {k: 0 for k in self.interval_us}
        self._next_any = 0  # no stream is due before this time

    def set_interval(self, msg_id: int, interval_us: float, now_us: int) -> bool:
        """``interval_us`` > 0: that interval (at least ``min_interval_us``); 0: the default; < 0: stopped
        (MAV_CMD_SET_MESSAGE_INTERVAL as PX4 reads it)."""
        if msg_id not in self.interval_us:
            return False
        if interval_us == 0:
            iv = self.default_us[msg_id]
        elif interval_us < 0:
            iv = -1
        else:
            iv = max(self.min_interval_us, int(round(interval_us)))
        self.interval_us[msg_id] = iv
        self.next_us[msg_id] = now_us  # first message right away
        self._next_any = min(self._next_any, now_us)
        return True

    def reset(self, now_us: int) -> None:
        """Every stream due at ``now_us`` (a restart of the schedule)."""
        self.next_us = {k: now_us for k in self.next_us}
        self._next_any = now_us

    def due(self, now_us: int, only: frozenset | None = None) -> list[int]:
        """The streams due at ``now_us`` (among ``only`` if given), their next due times advanced."""
        if now_us < self._next_any:
            return []
        out = []
        nxt_any = None
        next_us = self.next_us
        for k, iv in self.interval_us.items():
            if iv <= 0:
                continue
            nxt = next_us[k]
            if now_us >= nxt and (only is None or k in only):
                nxt += iv
                if nxt <= now_us:  # fell behind (e.g. after a pause): realign instead of bursting
                    nxt = now_us + iv - (now_us - nxt) % iv
                next_us[k] = nxt
                out.append(k)
            if nxt_any is None or nxt < nxt_any:
                nxt_any = nxt
        self._next_any = nxt_any if nxt_any is not None else 1 << 62
        return out


def _cov(d: tuple[float, ...]) -> list[float]:
    """Upper-right triangle of a 6x6 matrix with diagonal d (21 floats, row-major)."""
    out, i = [], 0
    for r in range(6):
        for c in range(r, 6):
            out.append(d[r] if r == c else 0.0)
    return out


def _ms(t_us: int) -> int:
    return (t_us // 1000) & 0xFFFFFFFF


def b_heartbeat(src, now, est):
    c = src.commander
    return M.MAVLink_heartbeat_message(src.mav_type, M.MAV_AUTOPILOT_PX4, base_mode(c.mode, c.armed),
                                       custom_mode(c.mode), system_status(c), 3)


def b_sys_status(src, now, est):
    health = _SENSORS if src.estimator.ready else 0
    return M.MAVLink_sys_status_message(_SENSORS, _SENSORS, health, 100, 0xFFFF, -1, -1, 0,
                                        src.stats.bad_frames_total(), 0, 0, 0, 0)


def b_gps_raw_int(src, now, est):
    g = src.sensors.gps
    if g is None:
        return M.MAVLink_gps_raw_int_message(now, 0, 0, 0, 0, 65535, 65535, 65535, 65535, 0)
    return M.MAVLink_gps_raw_int_message(g.time_usec, g.fix_type, g.lat, g.lon, g.alt, g.eph, g.epv, g.vel,
                                         g.cog, g.satellites_visible)


def b_attitude(src, now, est):
    r, p, y = est.euler_rad()
    w = est.omega_b_rad_s
    return M.MAVLink_attitude_message(_ms(now), r, p, y, w[0], w[1], w[2])


def b_attitude_quaternion(src, now, est):
    q, w = est.q_nb, est.omega_b_rad_s
    return M.MAVLink_attitude_quaternion_message(_ms(now), q[0], q[1], q[2], q[3], w[0], w[1], w[2])


def b_local_position_ned(src, now, est):
    p, v = est.pos_ned_m, est.vel_ned_m_s
    return M.MAVLink_local_position_ned_message(_ms(now), p[0], p[1], p[2], v[0], v[1], v[2])


def b_global_position_int(src, now, est):
    v = est.vel_ned_m_s
    hdg = int(round(math.degrees(est.euler_rad()[2]) * 100)) % 36000
    return M.MAVLink_global_position_int_message(
        _ms(now), int(round(est.lat_deg * 1e7)), int(round(est.lon_deg * 1e7)), int(round(est.alt_msl_m * 1000)),
        int(round(-est.pos_ned_m[2] * 1000)), _i16(v[0] * 100), _i16(v[1] * 100), _i16(v[2] * 100), hdg)


def b_vfr_hud(src, now, est):
    v = est.vel_ned_m_s
    hdg = int(round(math.degrees(est.euler_rad()[2]))) % 360
    return M.MAVLink_vfr_hud_message(est.airspeed_m_s, math.hypot(v[0], v[1]), hdg,
                                     int(round(100 * src.flight.throttle())), est.alt_msl_m, -v[2])


def b_highres_imu(src, now, est):
    s = src.sensors.imu
    if s is None:
        return None
    return M.MAVLink_highres_imu_message(s.time_usec, s.xacc, s.yacc, s.zacc, s.xgyro, s.ygyro, s.zgyro,
                                         s.xmag, s.ymag, s.zmag, s.abs_pressure, s.diff_pressure,
                                         s.pressure_alt, s.temperature, s.fields_updated & 0x1FFF, 0)


def b_scaled_pressure(src, now, est):
    s = src.sensors.imu
    if s is None:
        return None
    return M.MAVLink_scaled_pressure_message(_ms(now), s.abs_pressure, s.diff_pressure, int(s.temperature * 100))


_odometry_cov: tuple = (None, None, None)  # (estimator config, pose, velocity covariance) of the last call


def _covariances(c) -> tuple[list[float], list[float]]:
    global _odometry_cov
    if _odometry_cov[0] is not c:  # the EST_* parameters changed (a new config object)
        tilt, yaw = math.radians(c.tilt_sd_deg), math.radians(c.yaw_sd_deg)
        pose = _cov((c.pos_ne_sd_m ** 2, c.pos_ne_sd_m ** 2, c.pos_d_sd_m ** 2, tilt ** 2, tilt ** 2, yaw ** 2))
        vel = _cov((c.vel_sd_m_s ** 2,) * 3 + (c.rate_sd_rad_s ** 2,) * 3)
        _odometry_cov = (c, pose, vel)
    return _odometry_cov[1], _odometry_cov[2]


def b_odometry(src, now, est):
    p, q, w = est.pos_ned_m, est.q_nb, est.omega_b_rad_s
    if src.params.get_int("MAV_ODOM_VFRAME") == 1:
        child, v = M.MAV_FRAME_LOCAL_NED, est.vel_ned_m_s
    else:
        child, v = M.MAV_FRAME_BODY_FRD, est.vel_body_m_s()
    pose, vel = _covariances(src.estimator.cfg)
    return _odometry(est.time_us, M.MAV_FRAME_LOCAL_NED, child, p[0], p[1], p[2], q, v[0], v[1], v[2],
                     w[0], w[1], w[2], pose, vel, 0, M.MAV_ESTIMATOR_TYPE_AUTOPILOT, 100)


def b_extended_sys_state(src, now, est):
    on_ground = src.flight.landed
    landed = M.MAV_LANDED_STATE_ON_GROUND if on_ground else M.MAV_LANDED_STATE_IN_AIR
    if src.commander.mode == "LAND" and not on_ground:
        landed = M.MAV_LANDED_STATE_LANDING
    return M.MAVLink_extended_sys_state_message(M.MAV_VTOL_STATE_UNDEFINED, landed)


def b_home_position(src, now, est):
    o = src.home
    return M.MAVLink_home_position_message(int(round(o.lat0 * 1e7)), int(round(o.lon0 * 1e7)),
                                           int(round(o.alt0 * 1000)), 0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0],
                                           0.0, 0.0, 0.0, now)


def b_actuator_output_status(src, now, est):
    outputs = src.flight.outputs
    out = list(outputs) + [0.0] * (32 - len(outputs))
    return M.MAVLink_actuator_output_status_message(now, (1 << len(outputs)) - 1, out)


def b_autopilot_version(src, now, est):
    caps = (M.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | M.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
            | M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE | M.MAV_PROTOCOL_CAPABILITY_FLIGHT_TERMINATION)
    version = (1 << 24) | (13 << 16) | (3 << 8) | 0xFF  # reports "1.13.3 release": 139 passthrough era
    return M.MAVLink_autopilot_version_message(caps, version, version, 0, 0, [0] * 8, [0] * 8, [0] * 8,
                                               0, 0, 0x5E1F0000 + src.sysid)


BUILDERS = {
    HEARTBEAT: b_heartbeat, SYS_STATUS: b_sys_status, GPS_RAW_INT: b_gps_raw_int, ATTITUDE: b_attitude,
    ATTITUDE_QUATERNION: b_attitude_quaternion, LOCAL_POSITION_NED: b_local_position_ned,
    GLOBAL_POSITION_INT: b_global_position_int, VFR_HUD: b_vfr_hud, HIGHRES_IMU: b_highres_imu,
    SCALED_PRESSURE: b_scaled_pressure, ODOMETRY: b_odometry, EXTENDED_SYS_STATE: b_extended_sys_state,
    HOME_POSITION: b_home_position, ACTUATOR_OUTPUT_STATUS: b_actuator_output_status,
    AUTOPILOT_VERSION: b_autopilot_version,
}
NEEDS_ESTIMATE = frozenset({ATTITUDE, ATTITUDE_QUATERNION, LOCAL_POSITION_NED, GLOBAL_POSITION_INT,
                            VFR_HUD, ODOMETRY})
# built from the estimate (and parameters) alone: nothing else of the vehicle at their time goes into them
FROM_ESTIMATE = frozenset({ATTITUDE, ATTITUDE_QUATERNION, LOCAL_POSITION_NED, GLOBAL_POSITION_INT, ODOMETRY})
