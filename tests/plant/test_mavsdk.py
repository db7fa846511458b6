"""The software Pixhawk with MAVSDK (the ``mavsdk`` package, cmavsdk-based v4 API) as an independent
client: connect, telemetry, arm, offboard with actuator control, the quad climbs; then MAVSDK goes away
and the vehicle fails safe (Land) after COM_OF_LOSS_T, seen by a ground station on the GCS link."""

from __future__ import annotations

import math
import re
import time

import pytest
from pymavlink.dialects.v20 import common as mavlink

mavsdk = pytest.importorskip("mavsdk")
from mavsdk import ComponentType, Configuration, Mavsdk  # noqa: E402
from mavsdk.plugins.action import Action  # noqa: E402
from mavsdk.plugins.offboard import ActuatorControl, ActuatorControlGroup, Offboard  # noqa: E402
from mavsdk.plugins.telemetry import FlightMode, Telemetry  # noqa: E402

from tests.plant.mav_peer import MavClient, free_udp_port, start_plant, stop_plant  # noqa: E402

LAND = (4 << 16) | (6 << 24)


def _until(pred, timeout_s=15.0, step_s=0.05):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        v = pred()
        if v:
            return v
        time.sleep(step_s)
    return pred()


def test_mavsdk_connects_arms_flies_offboard_actuators_and_offboard_loss_lands():
    port = free_udp_port()
    gcs = MavClient()
    proc, ready = start_plant("--airframe", "quadrotor", "--mavlink", f"udpout:127.0.0.1:{port}",
                              "--gcs", f"udpout:127.0.0.1:{gcs.port}", "--realtime", "--quiet", "--seed", "2")
    sdk = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    try:
        sdk.add_any_connection(f"udpin://127.0.0.1:{port}")
        system = sdk.first_autopilot(20.0)
        assert system is not None, "MAVSDK found no autopilot"
        tel, act, off = Telemetry(system), Action(system), Offboard(system)
        pos = _until(lambda: (lambda p: p if not math.isnan(p.latitude_deg) else None)(tel.position()))
        assert pos is not None and abs(pos.latitude_deg - 45.5048) < 1e-4 and abs(pos.longitude_deg + 73.5772) < 1e-4
        assert abs(pos.absolute_altitude_m - 30.0) < 2.0
        q = tel.attitude_quaternion()
        assert abs(math.sqrt(q.w ** 2 + q.x ** 2 + q.y ** 2 + q.z ** 2) - 1.0) < 1e-3
        assert _until(lambda: tel.flight_mode() == FlightMode.MANUAL)
        assert tel.armed() is False
        act.arm()
        assert _until(lambda: tel.armed())
        off.set_actuator_control(ActuatorControl([ActuatorControlGroup([0.55, 0.55, 0.55, 0.55, 0, 0, 0, 0])]))
        time.sleep(0.3)  # let the setpoint stream start before asking for OFFBOARD (PX4 rule)
        off.start()
        assert _until(lambda: tel.flight_mode() == FlightMode.OFFBOARD)
        alt0 = pos.relative_altitude_m
        climbed = _until(lambda: tel.position().relative_altitude_m - alt0 > 1.5, timeout_s=10.0)
        assert climbed, "the quad must climb at 55 % on all motors"
        assert tel.in_air()
    finally:
        sdk.destroy()  # the offboard computer goes silent: no more setpoints
    try:
        fs = gcs.recv("STATUSTEXT", 10.0, cond=lambda m: "Failsafe" in m.text)
        assert fs is not None, "no failsafe after the offboard loss"
        gap = float(re.search(r"gap ([0-9.]+)s", fs.text).group(1))  # measured by the plant, simulation time
        assert 1.0 < gap <= 1.1
        assert "Land" in fs.text
        assert gcs.recv("HEARTBEAT", 5.0, cond=lambda h: h.custom_mode == LAND) is not None
        ext = gcs.recv("EXTENDED_SYS_STATE", 5.0)
        assert ext.landed_state in (mavlink.MAV_LANDED_STATE_LANDING, mavlink.MAV_LANDED_STATE_IN_AIR)
    finally:
        rc, out, err = stop_plant(proc)
        gcs.close()
    assert rc == 0, err
    assert '"failsafes": 1' in out
