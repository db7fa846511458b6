"""``unicontrol-plant`` / ``python -m plant`` as a process: READY line and ready file on free ports,
clean shutdown on SIGINT/SIGTERM with a STATS line, errors with exit code 2, HIL mode over TCP, bad
input to a running process."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
from pymavlink.dialects.v20 import common as mavlink

from tests.plant.mav_peer import ROOT, MavClient, Px4SimClient, start_plant, stop_plant

M = mavlink


def _stats(out: str) -> dict:
    line = [l for l in out.splitlines() if l.startswith("STATS ")][-1]
    return json.loads(line[6:])


def test_pixhawk_process_ready_file_parameters_bad_input_and_sigterm(tmp_path):
    ready_file = tmp_path / "ready.json"
    client = MavClient()
    proc, ready = start_plant("--airframe", "quadrotor", "--mavlink", f"udpout:127.0.0.1:{client.port}",
                              "--gcs", "udpin:127.0.0.1:0", "--ready-file", str(ready_file), "--realtime",
                              "--set", "COM_OF_LOSS_T=0.5", "--set", "gyro_noise_density=0.0005")
    try:
        assert ready["mode"] == "pixhawk" and ready["mavlink"] == f"udpout:127.0.0.1:{client.port}"
        info = json.loads(ready_file.read_text())
        assert info == ready | {"mavlink_local_port": int(ready["mavlink_local_port"]),
                                "gcs_local_port": int(ready["gcs_local_port"])}
        assert int(info["gcs_local_port"]) > 0
        assert client.wait_heartbeat() is not None
        client.send(M.MAVLink_param_request_read_message(1, 1, b"COM_OF_LOSS_T", -1))
        pv = client.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == "COM_OF_LOSS_T")
        assert pv.param_value == pytest.approx(0.5)  # --set NAME=VALUE reached the Pixhawk parameter
        client.send(M.MAVLink_param_request_read_message(1, 1, b"SIM_GYRO_ND", -1))
        pv = client.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == "SIM_GYRO_ND")
        assert pv.param_value == pytest.approx(0.0005)  # a plant knob, mirrored read-only
        client.send(M.MAVLink_param_set_message(1, 1, b"SIM_GYRO_ND", 0.1, M.MAV_PARAM_TYPE_REAL32))
        pv = client.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == "SIM_GYRO_ND")
        assert pv.param_value == pytest.approx(0.0005) and client.saw_text("read only")
        client.conn.write(b"\xfd\x09\x00\x00\x00\xff\xbe\x4c\x00\x00" + b"\x01" * 20)  # broken frame
        client.conn.write(os.urandom(300))
        ack = client.command(M.MAV_CMD_DO_SET_SERVO, 1, 1500)
        assert ack.result == M.MAV_RESULT_UNSUPPORTED  # still alive and answering
        time.sleep(1.2)  # let a status line come out
    finally:
        rc, out, err = stop_plant(proc, signal.SIGTERM)
        client.close()
    assert rc == 0, err
    stats = _stats(out)
    assert stats["link0"]["crc_errors"] + stats["link0"]["truncated_frames"] >= 1 and stats["link0"]["junk_bytes"] > 0
    assert stats["link0"]["foreign_datagrams"] == 0  # all of it came from the partner: the parser counted it
    assert stats["unsupported_commands"] == 1 and stats["sim_time_s"] > 0.5
    assert "REALTIME" in err  # the one-line status


def test_hil_process_serves_a_px4_like_peer_and_stops_on_sigint():
    proc, ready = start_plant("--airframe", "quadrotor", "--mode", "hil", "--hil", "tcpin:127.0.0.1:0", "--quiet")
    try:
        port = int(ready["hil_port"])
        assert ready["mode"] == "hil" and port > 0
        peer = Px4SimClient(port)
        peer.hello()
        t = []
        for _ in range(50):
            s = peer.recv_sensor(timeout_s=10.0)
            t.append(s.time_usec)
            peer.actuators([0.0] * 4, armed=False, lockstep=True, t_us=s.time_usec)
        peer.close()
    finally:
        rc, out, err = stop_plant(proc, signal.SIGINT)
    assert rc == 0, err
    assert all(b - a == 4000 for a, b in zip(t[1:], t[2:]))
    assert _stats(out)["actuator_msgs"] >= 49


@pytest.mark.parametrize("args, words", [
    (["--airframe", "no_such_airframe"], ["no_such_airframe"]),
    (["--airframe", "quadrotor", "--mavlink", "udpout:127.0.0.1:notaport"], ["notaport"]),
    (["--airframe", "quadrotor", "--mavlink", "carrier-pigeon:1"], ["carrier-pigeon", "scheme"]),
    (["--airframe", "quadrotor", "--mode", "hil", "--hil", "tcp:127.0.0.1:4560"], ["--hil", "tcpin:127.0.0.1:4560"]),
    (["--airframe", "quadrotor", "--set", "COM_OF_LOSS_T=-1"], ["COM_OF_LOSS_T"]),
    (["--airframe", "quadrotor", "--set", "novalue"], ["novalue"]),
    (["--airframe", "quadrotor", "--set", "SIM_GPS_HZ=5"], ["read-only", "gps_hz"]),
])
def test_bad_command_lines_exit_2_with_a_message(args, words):
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-m", "plant", *args, "--gcs", "none", "--duration", "0.1", "--quiet"],
                       capture_output=True, text=True, env=env, cwd=ROOT, timeout=60)
    assert r.returncode == 2, (r.stdout, r.stderr)
    for w in words:
        assert w in r.stderr


def test_console_script_duration_stops_by_itself():
    exe = shutil.which("unicontrol-plant")
    if exe is None:
        pytest.skip("package not installed (no unicontrol-plant on PATH)")
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([exe, "--airframe", "quadrotor", "--mavlink", "udpin:127.0.0.1:0", "--gcs", "none",
                        "--duration", "0.5", "--quiet"], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("READY mode=pixhawk")
    assert _stats(r.stdout)["sim_time_s"] >= 0.5
