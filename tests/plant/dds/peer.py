"""Test peers for the DDS face: the software Pixhawk in a child process (``python -m plant --dds``) and a scripted
offboard process in the test's own process — a real Cyclone participant built on ``px4dds.endpoints.offboard_side``
(never the offboard engineer's link), stamping its samples as DDS-CONTRACT §2 says.

* :func:`dds_plant` starts ``python -m plant --airframe … --dds --dds-domain N …`` (lockstep, frozen start, no
  ground station) and yields ``(process, ready_fields)``; :func:`stop` returns its ``STATS`` as a dict.
* :class:`OffboardPeer`: ``step(controls)`` writes one control step (OffboardControlMode + ActuatorMotors, or
  + thrust/torque) on the control clock and returns the VehicleOdometry of the period it bought;
  ``command(...)`` sends a VehicleCommand and returns its ack; ``status()`` the latest VehicleStatus.
"""

from __future__ import annotations

import json
import math
import time
from contextlib import contextmanager

from px4dds.config import open_participant, pick_free_domain
from px4dds.endpoints import offboard_side
from px4dds.version import parse_px4_version
from tests.plant.mav_peer import start_plant, stop_plant

PERIOD_US = 5000
NAN = math.nan
_USED: set[int] = set()


def free_domain() -> int:
    d = pick_free_domain(start=60, exclude=frozenset(_USED))
    _USED.add(d)
    return d


@contextmanager
def dds_plant(*extra: str, airframe: str = "quadrotor", domain: int | None = None, namespace: str | None = None,
              px4: str = "1.16", seed: int = 5, initial: str = "ground"):
    domain = free_domain() if domain is None else domain
    args = ["--airframe", airframe, "--dds", "--dds-domain", str(domain), "--px4", px4, "--gcs", "none",
            "--lockstep", "--frozen-start", "--seed", str(seed), "--initial", initial, "--quiet", *extra]
    if namespace:
        args += ["--dds-namespace", namespace]
    proc, fields = start_plant(*args)
    try:
        yield proc, fields
    finally:
        if proc.poll() is None:
            stop_plant(proc)


def stop(proc) -> dict:
    """Stop the plant (SIGINT) and return its STATS."""
    rc, out, err = stop_plant(proc)
    rows = [line for line in out.splitlines() if line.startswith("STATS ")]
    assert rc == 0 and rows, f"rc={rc}\n{out}\n{err}"
    return json.loads(rows[-1][6:])


class OffboardPeer:
    """The offboard side of one vehicle (module docstring)."""

    def __init__(self, domain: int, px4: str = "1.16", namespace: str | None = None):
        self.ms = parse_px4_version(px4)
        self.participant = open_participant(domain)
        self.side = offboard_side(self.participant, self.ms, namespace, reader_depth=32)
        self.w, self.r = self.side.writers, self.side.readers
        self.idl = self.ms.idl
        self.base_us: int | None = None
        self.k = 0
        self.last_odometry = None
        self.last_status = None
        self.acks: list = []
        self.level = "direct_actuator"
        self.stream_ocm = True

    # ------------------------------------------------------------ reading
    def _drain(self, key):
        return [s for s in self.r[key].take(N=64) if s.sample_info.valid_data]

    def status(self, timeout_s: float = 5.0):
        """The newest VehicleStatus received (waits only for the first). The vehicle publishes it on a change
        before it acks the command that made it, so after an ack this is the status the command left."""
        end = time.monotonic() + timeout_s
        while True:
            got = self._drain("vehicle_status")
            if got:
                self.last_status = got[-1]
            if self.last_status is not None:
                return self.last_status
            if time.monotonic() > end:
                raise AssertionError("no VehicleStatus")
            time.sleep(0.005)

    def latest(self, key, timeout_s: float = 5.0):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            got = self._drain(key)
            if got:
                return got[-1]
            time.sleep(0.002)
        raise AssertionError(f"no {key}")

    def first_odometry(self, timeout_s: float = 10.0):
        self.last_odometry = self.latest("vehicle_odometry", timeout_s)
        self.base_us = self.last_odometry.timestamp_sample
        return self.last_odometry

    # ------------------------------------------------------------ writing
    def _stamp(self) -> int:
        return self.base_us + self.k * PERIOD_US

    def write_ocm(self, level: str | None = None) -> None:
        level = level or self.level
        self.w["offboard_control_mode"].write(self.idl("offboard_control_mode")(timestamp=self._stamp(),
                                                                               **{level: True}))

    def step(self, controls=None, thrust=None, torque=None, reversible: int = 0, servos=None, timeout_s=10.0):
        """One control step; the odometry of the period it bought."""
        self.k += 1
        stamp, sample = self._stamp(), self.last_odometry.timestamp_sample
        if self.stream_ocm:
            self.write_ocm()
        if servos is not None:
            ctl = list(servos) + [NAN] * (len(self.idl("actuator_servos")().control) - len(servos))
            self.w["actuator_servos"].write(self.idl("actuator_servos")(timestamp=stamp, timestamp_sample=sample,
                                                                         control=ctl))
        if torque is not None:
            self.w["vehicle_thrust_setpoint"].write(self.idl("vehicle_thrust_setpoint")(
                timestamp=stamp, timestamp_sample=sample, xyz=list(thrust)))
            self.w["vehicle_torque_setpoint"].write(self.idl("vehicle_torque_setpoint")(
                timestamp=stamp, timestamp_sample=sample, xyz=list(torque)))
        else:
            ctl = list(controls) + [NAN] * (12 - len(controls))
            self.w["actuator_motors"].write(self.idl("actuator_motors")(
                timestamp=stamp, timestamp_sample=sample, reversible_flags=reversible, control=ctl))
        return self._next_odometry(timeout_s)

    def _next_odometry(self, timeout_s: float):
        end, prev = time.monotonic() + timeout_s, self.last_odometry.timestamp
        while time.monotonic() < end:
            for o in self._drain("vehicle_odometry"):
                if o.timestamp > prev:
                    self.last_odometry = o
                    return o
            time.sleep(0.0002)
        raise AssertionError(f"no odometry after step {self.k}")

    def steps(self, n: int, controls=(0.0, 0.0, 0.0, 0.0), **kw):
        return [self.step(controls, **kw) for _ in range(n)]

    def command(self, command: int, *params: float, target=(1, 1), timeout_s: float = 3.0):
        """A VehicleCommand; its ack (None if none came within ``timeout_s``)."""
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        self.w["vehicle_command"].write(self.idl("vehicle_command")(
            timestamp=self.last_odometry.timestamp if self.last_odometry else 0, param1=p[0], param2=p[1],
            param3=p[2], param4=p[3], param5=p[4], param6=p[5], param7=p[6], command=command,
            target_system=target[0], target_component=target[1], source_system=245, source_component=191,
            from_external=True))
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            got = self._drain("vehicle_command_ack")
            self.acks += got
            mine = [a for a in got if a.command == command]
            if mine:
                return mine[-1]
            time.sleep(0.002)
        return None
