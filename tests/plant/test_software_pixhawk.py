"""Integration: the link against the real software Pixhawk (``python -m plant``, JSBSim quadrotor) as a
subprocess on free loopback ports, in lockstep — connect, streams, arm, offboard, the control loop, close."""

import json
import os
import select
import subprocess
import sys
import time
from pathlib import Path

import pytest
from pymavlink import mavutil

from unicontrol_offboard.link import Session

ROOT = Path(__file__).resolve().parents[2]


def _start_plant(port, tmp_path, *extra):
    err = open(tmp_path / "plant.stderr", "w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "plant", "--airframe", "quadrotor", "--mavlink", f"udpout:127.0.0.1:{port}",
         "--gcs", "none", "--quiet", "--seed", "1", *extra],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=err, text=True, env=dict(os.environ, PYTHONUNBUFFERED="1"))
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        if select.select([proc.stdout], [], [], 0.5)[0]:
            line = proc.stdout.readline()
            if line.startswith("READY"):
                return proc
            if not line and proc.poll() is not None:
                break
    proc.kill()
    pytest.fail(f"plant did not start: {(tmp_path / 'plant.stderr').read_text()[-2000:]}")


def _stop_plant(proc):
    proc.terminate()
    out, _ = proc.communicate(timeout=20)
    stats = [l for l in out.splitlines() if l.startswith("STATS ")]
    return json.loads(stats[-1][len("STATS "):]) if stats else {}


def test_offboard_cycle_against_software_pixhawk(tmp_path):
    tlog = tmp_path / "sil.tlog"
    session = Session.open("udp://127.0.0.1:0", tlog=str(tlog))
    proc = _start_plant(session.transport.local_address[1], tmp_path)
    try:
        with session:
            session.connect(timeout_s=20.0)
            assert session.vehicle.autopilot == 12  # MAV_AUTOPILOT_PX4
            report = session.request_streams(200.0, check_s=0.3)
            assert report["driver"] == "odometry"
            idle = [0.0, 0.0, 0.0, 0.0]
            session.hold_setpoint(idle)
            session.arm()
            session.start_offboard(idle)
            assert session.vehicle.mode == "OFFBOARD" and session.vehicle.armed
            session.hold_setpoint(None)
            stamps, latencies = [], []
            for _ in range(100):
                ev = session.wait_state(2.0)
                assert ev is not None, "state stream stopped"
                latencies.append(session.send_actuators(idle) - ev.arrival_ns)
                stamps.append(ev.time_us)
            steps = [b - a for a, b in zip(stamps, stamps[1:])]
            # lockstep: one 5 ms control period per actuator message, exactly
            assert steps.count(5000) >= 95, steps
            assert all(lat > 0 for lat in latencies)
            assert abs(ev.state.p_i[2]) < 1.0 and ev.state.q[0] ** 2 > 0.9  # idle on the ground, level
            assert session.vehicle.on_ground
        # close(): OFFBOARD -> AUTO.LOITER (Hold), and disarmed because it is on the ground
        assert session.close_errors == []
        assert session.vehicle.mode == "AUTO.LOITER" and not session.vehicle.armed
    finally:
        stats = _stop_plant(proc)
    assert stats.get("setpoints_applied", 0) >= 100 and stats.get("rejected_nan") == 0
    log = mavutil.mavlink_connection(str(tlog))
    n = 0
    while log.recv_match(type="SET_ACTUATOR_CONTROL_TARGET") is not None:
        n += 1
    assert n == session.stats.actuator_msgs
