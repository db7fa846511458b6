"""HIL and software-Pixhawk throughput, measured (never asserted).

    python benchmarks/bench_hil.py [--seconds 5] [--airframe quadrotor]

1. bare plant: physics steps/s (plant.step + plant.sensors), for reference;
2. software Pixhawk in-process: physics steps/s through HilBridge ⇄ SoftwarePixhawk (1 exchange per
   step, HIL_STATE_QUATERNION every step, estimator, streams at their defaults);
3. HIL over loopback TCP in lockstep: ``python -m plant --mode hil`` in a child process, this process
   is the PX4-like peer (HIL_SENSOR in, HIL_ACTUATOR_CONTROLS out, pymavlink both ways): round trips/s
   and simulation speed (dt 4 ms per round trip);
4. software-Pixhawk lockstep over UDP: ``python -m plant`` in a child process, this process is the
   offboard computer (ODOMETRY in at 200 Hz, SET_ACTUATOR_CONTROL_TARGET out, one per 5 ms period):
   control periods/s and simulation speed.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

from plant.physics import Plant, PlantConfig  # noqa: E402
from plant.pixhawk_runner import build_software_pixhawk  # noqa: E402
from tests.plant.mav_peer import MavClient, Px4SimClient, start_plant, stop_plant  # noqa: E402

M = mavlink


def bench_bare(airframe: str, seconds: float) -> float:
    plant = Plant(PlantConfig(airframe=airframe))
    plant.set_actuators([0.0] * len(plant.output_names), False)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(1000):
            plant.step()
            plant.sensors
        n += 1000
    return n / (time.perf_counter() - t0)


def bench_pixhawk_inprocess(airframe: str, seconds: float) -> float:
    cfg = PlantConfig(airframe=airframe)
    loop = build_software_pixhawk(Plant(cfg), cfg, mavlink_url="udpin:127.0.0.1:0", gcs_url=None, log=lambda s: None)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(1000):
            loop.step()
            loop.px.service_streams()
        n += 1000
    for link in loop.links:
        link.close()
    return n / (time.perf_counter() - t0)


def bench_hil_tcp(airframe: str, seconds: float) -> tuple[float, float]:
    proc, ready = start_plant("--airframe", airframe, "--mode", "hil", "--hil", "tcp:127.0.0.1:0", "--quiet")
    try:
        peer = Px4SimClient(int(ready["hil_port"]))
        peer.hello()
        s = peer.recv_sensor(10.0)
        n, t0, first = 0, time.perf_counter(), s.time_usec
        while time.perf_counter() - t0 < seconds:
            peer.actuators([0.0] * 4, armed=False, lockstep=True, t_us=s.time_usec)
            s = peer.recv_sensor(10.0)
            n += 1
        wall = time.perf_counter() - t0
        sim = (s.time_usec - first) * 1e-6
        peer.close()
    finally:
        stop_plant(proc)
    return n / wall, sim / wall


def bench_pixhawk_lockstep(airframe: str, seconds: float) -> tuple[float, float]:
    client = MavClient()
    proc, _ = start_plant("--airframe", airframe, "--mavlink", f"udpout:127.0.0.1:{client.port}", "--gcs", "none",
                          "--lockstep", "--quiet")
    try:
        client.wait_heartbeat()
        client.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ODOMETRY, 5000)
        client.actuators([0.0] * 4)  # lockstep starts; drop what the real-time prelude queued
        while client.recv(timeout_s=0.3) is not None:
            pass
        client.actuators([0.0] * 4)
        od = client.recv("ODOMETRY", 10.0)
        n, t0, first = 0, time.perf_counter(), od.time_usec
        while time.perf_counter() - t0 < seconds:
            client.actuators([0.0] * 4, t_us=first + 5000 * (n + 1))  # a 200 Hz control clock
            od = client.recv("ODOMETRY", 10.0)
            n += 1
        wall = time.perf_counter() - t0
        sim = (od.time_usec - first) * 1e-6
    finally:
        stop_plant(proc)
        client.close()
    return n / wall, sim / wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--airframe", default="quadrotor")
    a = ap.parse_args(argv)
    print(f"airframe {a.airframe}, {a.seconds:g} s per measurement")
    print(f"bare plant (step + sensors)             {bench_bare(a.airframe, a.seconds):10.0f} steps/s")
    print(f"software Pixhawk in-process (1 kHz HIL) {bench_pixhawk_inprocess(a.airframe, a.seconds):10.0f} steps/s")
    rt, speed = bench_hil_tcp(a.airframe, a.seconds)
    print(f"HIL lockstep over TCP (dt 4 ms)         {rt:10.0f} HIL_SENSOR/actuator round trips/s  (x{speed:.1f} real time)")
    rt, speed = bench_pixhawk_lockstep(a.airframe, a.seconds)
    print(f"software-Pixhawk lockstep over UDP      {rt:10.0f} control periods/s (5 ms)     (x{speed:.1f} real time)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
