"""HIL and software-Pixhawk throughput, measured (never asserted).

    python benchmarks/bench_hil.py [--seconds 5] [--airframe quadrotor]

1. bare plant: physics steps/s (plant.step + plant.sensors), for reference;
2. software Pixhawk in-process: physics steps/s through HilBridge ⇄ SoftwarePixhawk with the estimator and
   the streams at their defaults, (a) one exchange per physics step (HIL_STATE_QUATERNION every step), and
   (b) one exchange per 5 ms control period, as the software Pixhawk runs in the SIL (``--exchange-ms 5``);
3. HIL over loopback TCP in lockstep: ``python -m plant --mode hil`` in a child process, this process
   is the PX4-like peer (HIL_SENSOR in, HIL_ACTUATOR_CONTROLS out, pymavlink both ways): round trips/s
   and simulation speed (dt 4 ms per round trip);
4. software-Pixhawk lockstep over UDP: ``python -m plant`` in a child process (as the embedded SIL starts
   it), this process a lean offboard computer (raw frames, busy-polling like the real link on loopback:
   ODOMETRY in at 200 Hz, SET_ACTUATOR_CONTROL_TARGET out, one per 5 ms period): control periods/s and
   simulation speed — the plant's side of the SIL loop alone.
"""

from __future__ import annotations

import argparse
import os
import select
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

from plant.physics.model import Plant, PlantConfig  # noqa: E402
from plant.pixhawk.runner import build_software_pixhawk  # noqa: E402
from tests.plant.mav_peer import Px4SimClient, start_plant, stop_plant  # noqa: E402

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


def bench_pixhawk_inprocess(airframe: str, seconds: float, exchange_steps: int = 1) -> float:
    cfg = PlantConfig(airframe=airframe)
    loop = build_software_pixhawk(Plant(cfg), cfg, mavlink_url="udpin:127.0.0.1:0", gcs_url=None, log=lambda s: None,
                                  exchange_steps=exchange_steps)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(1000 // exchange_steps):
            loop.step()
            loop.face.service_streams()
        n += 1000
    for link in loop.links:
        link.close()
    return n / (time.perf_counter() - t0)


def bench_hil_tcp(airframe: str, seconds: float) -> tuple[float, float]:
    proc, ready = start_plant("--airframe", airframe, "--mode", "hil", "--hil", "tcpin:127.0.0.1:0", "--quiet")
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


def _odometry_time(data: bytes) -> int | None:
    """time_usec of an ODOMETRY (331) frame at the start of ``data`` (MAVLink 2), else None."""
    if len(data) >= 18 and data[0] == 0xFD and data[7] | (data[8] << 8) | (data[9] << 16) == M.MAVLINK_MSG_ID_ODOMETRY:
        return int.from_bytes(data[10:18].ljust(8, b"\0"), "little")
    return None


def bench_pixhawk_lockstep(airframe: str, seconds: float) -> tuple[float, float]:
    import socket

    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.setblocking(False)
    proc, _ = start_plant("--airframe", airframe, "--mavlink", f"udpout:127.0.0.1:{sock.getsockname()[1]}",
                          "--gcs", "none", "--lockstep", "--frozen-start", "--initial", "air:15:0" if
                          airframe == "quadrotor" else "air:30:9", "--quiet")
    mav = M.MAVLink(None, 245, 191)
    peer = None

    poller = select.poll()
    poller.register(sock, select.POLLIN)

    def recv(timeout_s: float = 10.0):
        nonlocal peer
        end = time.perf_counter() + timeout_s
        while time.perf_counter() < end:
            if poller.poll(0):
                data, peer = sock.recvfrom(65536)
                return data
            os.sched_yield()  # as the offboard link's busy-poll: on a shared core the plant goes first
        return None

    def send(msg):
        sock.sendto(msg.pack(mav), peer)

    def odometry():
        while (data := recv()) is not None:
            t = _odometry_time(data)
            if t is not None:
                return t
        raise RuntimeError("no ODOMETRY from the plant")

    try:
        recv()  # its first HEARTBEAT tells us its address
        send(M.MAVLink_command_long_message(1, 1, M.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                            M.MAVLINK_MSG_ID_ODOMETRY, 5000, 0, 0, 0, 0, 0))
        controls = [0.0] * 8
        send(M.MAVLink_set_actuator_control_target_message(0, 0, 1, 1, controls))  # lockstep starts
        time.sleep(0.3)
        while recv(0.05) is not None:  # the frozen start's streams
            pass
        send(M.MAVLink_set_actuator_control_target_message(0, 0, 1, 1, controls))
        first = odometry()
        n, t0, last = 0, time.perf_counter(), first
        while time.perf_counter() - t0 < seconds:
            send(M.MAVLink_set_actuator_control_target_message(first + 5000 * (n + 1), 0, 1, 1, controls))
            last = odometry()
            n += 1
        wall = time.perf_counter() - t0
        sim = (last - first) * 1e-6
    finally:
        stop_plant(proc)
        sock.close()
    return n / wall, sim / wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--airframe", default="quadrotor")
    a = ap.parse_args(argv)
    print(f"airframe {a.airframe}, {a.seconds:g} s per measurement")
    print(f"bare plant (step + sensors)             {bench_bare(a.airframe, a.seconds):10.0f} steps/s")
    print(f"software Pixhawk in-process (1 kHz HIL) {bench_pixhawk_inprocess(a.airframe, a.seconds):10.0f} steps/s")
    print(f"software Pixhawk in-process (5 ms HIL)  {bench_pixhawk_inprocess(a.airframe, a.seconds, 5):10.0f} steps/s"
          "  (the SIL's exchange period)")
    rt, speed = bench_hil_tcp(a.airframe, a.seconds)
    print(f"HIL lockstep over TCP (dt 4 ms)         {rt:10.0f} HIL_SENSOR/actuator round trips/s  (x{speed:.1f} real time)")
    rt, speed = bench_pixhawk_lockstep(a.airframe, a.seconds)
    print(f"software-Pixhawk lockstep over UDP      {rt:10.0f} control periods/s (5 ms)     (x{speed:.1f} real time, "
          "the plant's side of the SIL loop)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
