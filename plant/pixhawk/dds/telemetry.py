"""The DDS face's fmu/out topics: ``VehicleOdometry``, ``VehicleStatus``, ``VehicleControlMode``,
``VehicleLandDetected`` (and the acks, :mod:`plant.pixhawk.dds.commands`), when and with what.

* **VehicleOdometry** as EKF2 publishes it (``pose_frame`` and ``velocity_frame`` NED; ``q`` Hamilton w,x,y,z body
  FRD → NED; ``angular_velocity`` body FRD; variances: the estimate's configured σ² — position N, E, D, roll,
  pitch, yaw in rad², velocity; ``reset_counter``: estimator reconfigurations, the only jumps of this estimate).
  ``timestamp`` = the vehicle time it is published for, ``timestamp_sample`` = the truth sample the estimate
  stands for. In lockstep one per control period (DDS-CONTRACT §3; with ``pipeline``, at the period's start, as
  the MAVLink face sends ODOMETRY); otherwise every 10 ms of vehicle time — ``dds_topics.yaml`` bridges it at
  ``rate_limit: 100``. (At 200 Hz lockstep that is above the bridge's limit: the contract's one-per-period wins.)
* **VehicleStatus** and **VehicleControlMode** as commander does: at once when the status changes
  (:class:`plant.pixhawk.commander.StatusChanged`, or the offboard control level changes) and every 0.5 s of
  vehicle time; also after 0.5 s of wall time without one (a slow lockstep or a frozen start must not look like a
  dead vehicle).
* **VehicleLandDetected** (bridged by dds_topics.yaml, ``rate_limit: 5``) when ``landed`` changes and every 1 s.
"""

from __future__ import annotations

import dataclasses
import math
import time

from px4dds.types.constants import PoseFrame, VelocityFrame

from plant.pixhawk.dds.codec import OdometryWriter
from plant.pixhawk.dds.status import (VEHICLE_TYPE_FIXED_WING, VEHICLE_TYPE_ROTARY_WING, control_mode_fields,
                                      nav_state, status_fields)

ODOMETRY_INTERVAL_US = 10_000
STATUS_INTERVAL_US = 500_000
LAND_INTERVAL_US = 1_000_000
STATUS_KEEPALIVE_S = 0.5


def _variances(cfg) -> tuple:
    tilt, yaw = math.radians(cfg.tilt_sd_deg), math.radians(cfg.yaw_sd_deg)
    return ((cfg.pos_ne_sd_m ** 2, cfg.pos_ne_sd_m ** 2, cfg.pos_d_sd_m ** 2), (tilt * tilt, tilt * tilt, yaw * yaw),
            (cfg.vel_sd_m_s ** 2,) * 3)


class DdsTelemetry:
    """``side``: px4dds' PX4 side (writers by topic); the parts it reads: ``commander``, ``flight`` (clock,
    landed), ``estimator``; ``resets()``: the estimator's reset count; ``offboard_kind()``: the latest offboard
    control level (:func:`plant.pixhawk.dds.status.offboard_kind`)."""

    def __init__(self, side, *, commander, flight, estimator, stats, rotary_wing: bool, system_type: int,
                 system_id: int, resets, offboard_kind):
        ms, w = side.message_set, side.writers
        self._commander, self._flight, self._estimator, self._stats = commander, flight, estimator, stats
        self._resets, self._kind = resets, offboard_kind
        self._odometry = OdometryWriter(w["vehicle_odometry"], ms.idl("vehicle_odometry"))
        self._status_w, self._status_cls = w["vehicle_status"], ms.idl("vehicle_status")
        self._status_names = {f.name for f in dataclasses.fields(self._status_cls)}
        self._mode_w, self._mode_cls = w["vehicle_control_mode"], ms.idl("vehicle_control_mode")
        self._land_w = w.get("vehicle_land_detected")
        self._land_cls = ms.idl("vehicle_land_detected") if self._land_w is not None else None
        self._rotary = rotary_wing
        self._static = dict(vehicle_type=VEHICLE_TYPE_ROTARY_WING if rotary_wing else VEHICLE_TYPE_FIXED_WING,
                            system_type=system_type, system_id=system_id)
        self._var_cfg = self._var = None
        self._next_odo = self._next_status = self._next_land = 0
        self._ahead_us = -1  # the vehicle time whose odometry already went out ahead of its period
        self._last_status_wall = 0.0
        self._landed: bool | None = None
        self._nav, self._nav_since = None, 0
        self._armed_since = self._takeoff_us = 0

    # ------------------------------------------------------------ odometry
    def odometry(self, at_us: int) -> bool:
        """One VehicleOdometry for vehicle time ``at_us``; False if there is no estimate yet."""
        est = self._estimator.estimate(at_us)
        if est is None:
            return False
        cfg = self._estimator.cfg
        if cfg is not self._var_cfg:
            self._var_cfg, self._var = cfg, _variances(cfg)
        pv, av, vv = self._var
        self._odometry.write(at_us, est.time_us, PoseFrame.NED, est.pos_ned_m, est.q_nb, VelocityFrame.NED,
                             est.vel_ned_m_s, est.omega_b_rad_s, pv, av, vv, self._resets())
        self._stats.odometry_out += 1
        return True

    def odometry_ahead(self, at_us: int, next_sample_us: int) -> bool:
        if not self._estimator.predictable(at_us, next_sample_us):
            return False
        if self.odometry(at_us):
            self._ahead_us = at_us
        return True

    def period_done(self) -> None:
        """Lockstep: the granted period is over; its odometry (unless it went out ahead) and what is due."""
        now = self._flight.now_us
        if self._ahead_us != now:
            self.odometry(now)
        self._next_odo = now + ODOMETRY_INTERVAL_US
        self._slow(now, now)

    def service(self, schedule_us: int | None = None) -> None:
        """Real time / frozen start: what is due at ``schedule_us`` (default: vehicle time)."""
        now = self._flight.now_us
        clock = now if schedule_us is None else schedule_us
        if clock >= self._next_odo:
            self._next_odo = clock + ODOMETRY_INTERVAL_US
            self.odometry(now)
        self._slow(now, clock)

    def reset_schedule(self) -> None:
        self._next_odo = self._next_status = self._next_land = 0

    # ------------------------------------------------------- status & co
    def _slow(self, now: int, clock: int) -> None:
        if clock >= self._next_status:
            self.status()
            self._next_status = clock + STATUS_INTERVAL_US  # (a frozen start's clock is not the vehicle's)
        landed = self._flight.landed
        if landed != self._landed or clock >= self._next_land:
            self._next_land = clock + LAND_INTERVAL_US
            self.land_detected(landed)

    def keep_alive(self, wall_s: float) -> None:
        if wall_s - self._last_status_wall > STATUS_KEEPALIVE_S:
            self.status()

    def status(self) -> None:
        """VehicleStatus and VehicleControlMode now."""
        c, now = self._commander, self._flight.now_us
        nav = nav_state(c)
        if nav != self._nav:
            self._nav, self._nav_since = nav, now
        fields = status_fields(c, now_us=now, preflight_ok=self._estimator.ready, nav_since_us=self._nav_since,
                               armed_since_us=self._armed_since, takeoff_us=self._takeoff_us, **self._static)
        if "nav_state_display" in self._status_names:  # VehicleStatus v4 (release/1.18)
            fields.update(nav_state_display=nav, accepts_offboard_setpoints=fields["nav_state"] == 14)
        self._status_w.write(self._status_cls(**fields))
        self._mode_w.write(self._mode_cls(timestamp=now, **control_mode_fields(c, self._kind(), self._rotary)))
        self._stats.status_out += 1
        self._stats.control_mode_out += 1
        self._next_status = now + STATUS_INTERVAL_US
        self._last_status_wall = time.monotonic()

    def on_arming(self, armed: bool, now_us: int) -> None:
        if armed and not self._armed_since:
            self._armed_since, self._takeoff_us = now_us, 0
        elif not armed:
            self._armed_since = 0

    def land_detected(self, landed: bool) -> None:
        now = self._flight.now_us
        if self._commander.armed and self._landed and not landed and not self._takeoff_us:
            self._takeoff_us = now
        self._landed = landed
        if self._land_w is None:
            return
        self._land_w.write(self._land_cls(timestamp=now, landed=landed, maybe_landed=landed, ground_contact=landed,
                                          at_rest=landed and not self._commander.armed))
        self._stats.land_detected_out += 1
