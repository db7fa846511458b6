"""Parameters of the software Pixhawk and the MAVLink parameter protocol for them.

Names follow PX4 where PX4 has the parameter (same meaning, same default unless noted); the
estimator knobs (``EST_*``, see :mod:`plant.estimator`) and the simulation switches (``SIM_*``) are
ours. INT32 values travel **bytewise** in PARAM_VALUE/PARAM_SET's float field, as PX4 does
(AUTOPILOT_VERSION announces MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

INT32 = mavlink.MAV_PARAM_TYPE_INT32
REAL32 = mavlink.MAV_PARAM_TYPE_REAL32

# COM_OBL_ACT, the offboard-loss action without RC (PX4 v1.13 commander_params.c): -1 Disabled, 0 Land,
# 1 Hold, 2 Return, 3 Terminate, 4 Lockdown. An offboard-only setup has no RC, so this is the one PX4 uses
# (COM_OBL_RC_ACT, with RC, is kept with PX4's values and default but never applies here). Return needs a
# return-to-launch we do not fly: PX4's own fallback order (Return → Hold → Land) makes it Hold.
OBL_DISABLED, OBL_LAND, OBL_HOLD, OBL_RETURN, OBL_TERMINATE, OBL_LOCKDOWN = -1, 0, 1, 2, 3, 4


@dataclass(frozen=True)
class ParamDef:
    name: str
    ptype: int
    default: float
    lo: float
    hi: float
    doc: str


PARAMS: tuple[ParamDef, ...] = (
    ParamDef("COM_OF_LOSS_T", REAL32, 1.0, 0.05, 60.0, "Offboard loss timeout [s] (PX4 default 1.0)"),
    ParamDef("COM_OBL_ACT", INT32, OBL_LAND, -1, 4,
             "Offboard loss action (no RC): -1 Disabled, 0 Land, 1 Hold, 2 Return (Hold here), 3 Terminate, 4 Lockdown"),
    ParamDef("COM_OBL_RC_ACT", INT32, 0, -1, 7,
             "Offboard loss action, PX4 v1.14+ (the DDS vehicle): 0 Position, 1 Altitude, 2 Stabilized (no RC: "
             "Return), 3 Return (Hold here), 4 Land, 5 Hold, 6 Terminate, 7 Disarm; unused by the v1.13 vehicle"),
    ParamDef("COM_DISARM_LAND", REAL32, 2.0, -1.0, 20.0, "Disarm this long after landing [s]; <= 0 never"),
    ParamDef("COM_DISARM_PRFLT", REAL32, 10.0, -1.0, 60.0,
             "Disarm this long after arming if not taken off [s]; <= 0 never"),
    ParamDef("MPC_LAND_SPEED", REAL32, 0.7, 0.2, 3.0, "Land-mode descent rate [m/s] (PX4 default 0.7)"),
    ParamDef("MAV_SYS_ID", INT32, 1, 1, 250, "MAVLink system id (read at start)"),
    ParamDef("MAV_TYPE", INT32, 2, 0, 50, "MAV_TYPE from the airframe (read only)"),
    ParamDef("MAV_FWDEXTSP", INT32, 1, 0, 1, "Accept SET_ACTUATOR_CONTROL_TARGET in OFFBOARD (PX4 <= 1.13)"),
    ParamDef("THR_MDL_FAC", REAL32, 0.0, 0.0, 1.0,
             "Motor thrust curve (PX4 v1.14+ FunctionMotors, the DDS vehicle): thrust = f x^2 + (1-f) x"),
    ParamDef("MAV_ODOM_VFRAME", INT32, 0, 0, 1,
             "ODOMETRY velocity frame: 0 child_frame_id BODY_FRD (body velocity), 1 LOCAL_NED"),
    ParamDef("SIM_LOCKSTEP_DT", REAL32, 5.0, 1.0, 100.0,
             "Lockstep: simulation ms per actuator message when its time_usec gives no period"),
    ParamDef("SIM_SENS_NOISE", INT32, 1, 0, 1, "Sensor noise on (set at start, read only)"),
    # the plant's sensor knobs, read only here: set them at start with --set (plant/sensors/models.py names)
    ParamDef("SIM_GYRO_ND", REAL32, 1.8665e-4, 0.0, 1.0, "gyro_noise_density [rad/s/sqrt(Hz)] (read only)"),
    ParamDef("SIM_ACC_ND", REAL32, 1.86e-3, 0.0, 10.0, "accel_noise_density [m/s^2/sqrt(Hz)] (read only)"),
    ParamDef("SIM_MAG_ND", REAL32, 4e-4, 0.0, 1.0, "mag_noise_density [gauss/sqrt(Hz)] (read only)"),
    ParamDef("SIM_BARO_PA", REAL32, 1.0, 0.0, 1000.0, "baro_noise_pa [Pa] (read only)"),
    ParamDef("SIM_GPS_HZ", REAL32, 10.0, 0.0, 1000.0, "gps_hz [Hz] (read only)"),
    ParamDef("SIM_GPS_POS_M", REAL32, 0.8, 0.0, 100.0, "gps_pos_noise_m [m] (read only)"),
    ParamDef("SIM_GPS_DELAY", REAL32, 0.11, 0.0, 10.0, "gps_delay_s [s] (read only)"),
    ParamDef("EST_ERR_EN", INT32, 1, 0, 1, "Estimate errors on (0: truth delayed by EST_DELAY only)"),
    ParamDef("EST_DELAY", REAL32, 5.0, 0.0, 200.0, "Estimate latency [ms]"),
    ParamDef("EST_POS_NE_SD", REAL32, 0.5, 0.0, 20.0, "Horizontal position error sigma [m]"),
    ParamDef("EST_POS_D_SD", REAL32, 0.3, 0.0, 20.0, "Vertical position error sigma [m]"),
    ParamDef("EST_POS_TAU", REAL32, 30.0, 0.06, 3600.0, "Position error correlation time [s]"),
    ParamDef("EST_VEL_SD", REAL32, 0.05, 0.0, 5.0, "Velocity error sigma beyond the position drift's rate [m/s]"),
    ParamDef("EST_VEL_TAU", REAL32, 0.5, 0.01, 3600.0, "Its correlation time [s]"),
    ParamDef("EST_TILT_SD", REAL32, 0.5, 0.0, 30.0, "Roll/pitch error sigma [deg]"),
    ParamDef("EST_YAW_SD", REAL32, 2.0, 0.0, 90.0, "Yaw error sigma [deg]"),
    ParamDef("EST_ATT_TAU", REAL32, 10.0, 0.01, 3600.0, "Roll/pitch error correlation time [s]"),
    ParamDef("EST_YAW_TAU", REAL32, 30.0, 0.01, 3600.0, "Yaw error correlation time [s]"),
    ParamDef("EST_RATE_SD", REAL32, 0.0013, 0.0, 1.0, "Body-rate white error sigma [rad/s]"),
)

SENSOR_MIRRORS = {"SIM_GYRO_ND": "gyro_noise_density", "SIM_ACC_ND": "accel_noise_density",
                  "SIM_MAG_ND": "mag_noise_density", "SIM_BARO_PA": "baro_noise_pa", "SIM_GPS_HZ": "gps_hz",
                  "SIM_GPS_POS_M": "gps_pos_noise_m", "SIM_GPS_DELAY": "gps_delay_s"}
READ_ONLY = frozenset({"MAV_TYPE", "SIM_SENS_NOISE", "MAV_SYS_ID"} | set(SENSOR_MIRRORS))


def sensor_mirrors(sensor_cfg) -> dict[str, float]:
    """Values of the read-only SIM_* sensor parameters from the plant's sensor configuration."""
    if sensor_cfg is None:
        return {}
    return {p: float(getattr(sensor_cfg, k)) for p, k in SENSOR_MIRRORS.items() if hasattr(sensor_cfg, k)}


def encode_value(value: float, ptype: int) -> float:
    """Value as it travels in the float field (bytewise for INT32, as PX4)."""
    if ptype == INT32:
        return struct.unpack("<f", struct.pack("<i", int(value)))[0]
    return float(value)


def decode_value(raw: float, ptype: int) -> float:
    if ptype == INT32:
        return float(struct.unpack("<i", struct.pack("<f", raw))[0])
    return float(raw)


class ParamError(ValueError):
    pass


class ParamStore:
    """Named values with types and ranges; ``on_change(name, value)`` runs after a successful set."""

    def __init__(self, overrides: dict[str, float] | None = None, on_change=None):
        self.defs = {p.name: p for p in PARAMS}
        self.order = [p.name for p in PARAMS]
        self.values = {p.name: float(p.default) for p in PARAMS}
        self.on_change = on_change
        for k, v in (overrides or {}).items():
            self.set(k, v, force=True)

    def __contains__(self, name: str) -> bool:
        return name in self.defs

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    def get_int(self, name: str) -> int:
        return int(self.values[name])

    def set(self, name: str, value: float, force: bool = False) -> float:
        """Set and return the stored value; raises :class:`ParamError` naming the parameter."""
        d = self.defs.get(name)
        if d is None:
            raise ParamError(f"unknown parameter {name!r}")
        if name in READ_ONLY and not force:
            raise ParamError(f"{name} is read only")
        value = float(value)
        if not math.isfinite(value):
            raise ParamError(f"{name}: {value} is not finite")
        if d.ptype == INT32:
            if value != int(value):
                raise ParamError(f"{name}: {value} is not an integer")
        if not d.lo <= value <= d.hi:
            raise ParamError(f"{name}: {value:g} outside {d.lo:g}..{d.hi:g}")
        self.values[name] = value
        if self.on_change is not None:
            self.on_change(name, value)
        return value

    def value_message(self, name: str) -> "mavlink.MAVLink_param_value_message":
        d = self.defs[name]
        return mavlink.MAVLink_param_value_message(
            name.encode(), encode_value(self.values[name], d.ptype), d.ptype, len(self.order),
            self.order.index(name))


def estimator_config(p: "ParamStore"):
    """The EST_* parameters as a :class:`plant.estimator.EstimatorConfig`."""
    from plant.pixhawk.estimator import EstimatorConfig
    return EstimatorConfig(
        enabled=bool(p.get_int("EST_ERR_EN")), delay_s=p["EST_DELAY"] * 1e-3,
        pos_ne_sd_m=p["EST_POS_NE_SD"], pos_d_sd_m=p["EST_POS_D_SD"], pos_tau_s=p["EST_POS_TAU"],
        vel_sd_m_s=p["EST_VEL_SD"], vel_tau_s=p["EST_VEL_TAU"], tilt_sd_deg=p["EST_TILT_SD"],
        yaw_sd_deg=p["EST_YAW_SD"], att_tau_s=p["EST_ATT_TAU"], yaw_tau_s=p["EST_YAW_TAU"],
        rate_sd_rad_s=p["EST_RATE_SD"])
