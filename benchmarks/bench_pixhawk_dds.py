"""The software Pixhawk's side of the lockstep loop, over DDS beside over MAVLink, measured (never asserted).

    python benchmarks/bench_pixhawk_dds.py [--seconds 5] [--airframe quadrotor]

For each link the software Pixhawk runs in a child process (lockstep, frozen start, air start, no ground station;
``python -m plant`` as the SIL starts it, and the same loop with its wait spin off) and this process is a lean
offboard computer answering every state at once with one control step — over MAVLink raw
SET_ACTUATOR_CONTROL_TARGET frames (as benchmarks/bench_hil.py), over DDS a px4dds offboard-side participant
writing OffboardControlMode + ActuatorMotors. Printed: control periods per second and the plant process's CPU
time (user + system of all its threads, Cyclone's included, from /proc) per control period. With the spin on
(the default, 2 ms) the CPU includes the polling while the peer computes, so a slower peer costs the plant more;
with ``spin 0`` it is the plant's own work per period.
"""

from __future__ import annotations

import argparse
import math
import os
import select
import socket
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from px4dds.config import loopback_uri, open_participant, pick_free_domain  # noqa: E402

os.environ.setdefault("CYCLONEDDS_URI", loopback_uri())

from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

from px4dds.endpoints import offboard_side  # noqa: E402
from px4dds.version import parse_px4_version  # noqa: E402
from tests.plant.mav_peer import start_plant, stop_plant  # noqa: E402

M = mavlink
TICK = os.sysconf("SC_CLK_TCK")


def cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK  # utime + stime


def child(argv) -> int:
    """``--child LINK AIRFRAME SPIN_S TARGET``: the CLI's software Pixhawk with ``spin_s`` (TARGET: a UDP port or a
    DDS domain), READY on stdout, SIGINT stops it."""
    import signal

    from plant.physics.model import Plant, PlantConfig
    from plant.pixhawk.dds.face import DdsConfig
    from plant.pixhawk.runner import build_software_pixhawk
    link, airframe, spin_s, target = argv
    cfg = PlantConfig(airframe=airframe, initial=_initial(airframe))
    dds = DdsConfig(parse_px4_version("1.16"), int(target)) if link == "dds" else None
    loop = build_software_pixhawk(Plant(cfg), cfg, mavlink_url=f"udpout:127.0.0.1:{target}", gcs_url=None,
                                  frozen_start=True, log=lambda s: None, exchange_steps=5, spin_s=float(spin_s),
                                  dds=dds)
    stop = []
    signal.signal(signal.SIGINT, lambda *a: stop.append(1))
    print("READY mode=bench", flush=True)
    loop.run(lambda: bool(stop))
    return 0


def _initial(airframe: str) -> str:
    return "air:15:0" if airframe == "quadrotor" else "air:30:9"


def _measure(proc, step, seconds: float) -> tuple[float, float]:
    for _ in range(200):  # warm up
        step()
    n, t0, c0 = 0, time.perf_counter(), cpu_s(proc.pid)
    while time.perf_counter() - t0 < seconds:
        step()
        n += 1
    wall, cpu = time.perf_counter() - t0, cpu_s(proc.pid) - c0
    return n / wall, cpu / n * 1e6


def _start(link: str, airframe: str, spin_s: float | None, target: int, *cli: str):
    if spin_s is None:
        return start_plant("--airframe", airframe, *cli, "--gcs", "none", "--lockstep", "--frozen-start",
                           "--initial", _initial(airframe), "--quiet")[0]
    import subprocess
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, __file__, "--child", link, airframe, str(spin_s), str(target)],
                            stdout=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    assert proc.stdout.readline().startswith("READY")
    return proc


def bench_mavlink(airframe: str, seconds: float, spin_s: float | None = None) -> tuple[float, float]:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.setblocking(False)
    port = sock.getsockname()[1]
    proc = _start("mavlink", airframe, spin_s, port, "--mavlink", f"udpout:127.0.0.1:{port}")
    mav, poller, peer = M.MAVLink(None, 245, 191), select.poll(), [None]
    poller.register(sock, select.POLLIN)

    def recv(timeout_s=10.0):
        end = time.perf_counter() + timeout_s
        while time.perf_counter() < end:
            if poller.poll(0):
                data, peer[0] = sock.recvfrom(65536)
                return data
            os.sched_yield()
        return None

    def send(msg):
        sock.sendto(msg.pack(mav), peer[0])

    def odometry() -> int:
        while (data := recv()) is not None:
            if len(data) > 18 and data[0] == 0xFD and int.from_bytes(data[7:10], "little") == 331:
                return int.from_bytes(data[10:18], "little")
        raise RuntimeError("no ODOMETRY")
    try:
        recv()
        send(M.MAVLink_command_long_message(1, 1, M.MAV_CMD_SET_MESSAGE_INTERVAL, 0, 331, 5000, 0, 0, 0, 0, 0))
        send(M.MAVLink_set_actuator_control_target_message(0, 0, 1, 1, [0.0] * 8))
        time.sleep(0.3)
        while recv(0.05) is not None:
            pass
        k, first = [0], odometry()

        def step():
            k[0] += 1
            send(M.MAVLink_set_actuator_control_target_message(first + 5000 * k[0], 0, 1, 1, [0.0] * 8))
            odometry()
        return _measure(proc, step, seconds)
    finally:
        stop_plant(proc)
        sock.close()


def bench_dds(airframe: str, seconds: float, spin_s: float | None = None) -> tuple[float, float]:
    domain, ms = pick_free_domain(start=200), parse_px4_version("1.16")
    proc = _start("dds", airframe, spin_s, domain, "--dds", "--dds-domain", str(domain))
    side = offboard_side(open_participant(domain), ms, None, reader_depth=8)
    odo_r, ocm_w, mot_w = side.readers["vehicle_odometry"], side.writers["offboard_control_mode"], \
        side.writers["actuator_motors"]
    ocm_cls, mot_cls = ms.idl("offboard_control_mode"), ms.idl("actuator_motors")
    last = [0]

    def odometry(timeout_s=10.0) -> int:
        end = time.perf_counter() + timeout_s
        while time.perf_counter() < end:
            for o in odo_r.take(N=8):
                if o.sample_info.valid_data and o.timestamp > last[0]:
                    last[0] = o.timestamp
                    return o.timestamp_sample
            os.sched_yield()
        raise RuntimeError("no VehicleOdometry")
    try:
        first = odometry(20.0)
        k = [0]
        controls = [0.0] * 4 + [math.nan] * 8

        def step():
            k[0] += 1
            t = first + 5000 * k[0]
            ocm_w.write(ocm_cls(timestamp=t, direct_actuator=True))
            mot_w.write(mot_cls(timestamp=t, timestamp_sample=t - 5000, control=controls))
            odometry()
        return _measure(proc, step, seconds)
    finally:
        stop_plant(proc)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--child"]:
        return child(argv[1:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--airframe", default="quadrotor")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each, alternating (the median is printed)")
    a = ap.parse_args(argv)
    print(f"airframe {a.airframe}, {a.seconds:g} s per measurement, lockstep 5 ms periods, median of {a.repeat}")
    for spin, label in ((None, "python -m plant (spin 2 ms)"), (0.0, "same loop, spin 0")):
        runs = {"MAVLink": [], "DDS": []}
        for _ in range(a.repeat):  # alternating, so that a change in the machine's load hits both
            for name, bench in (("MAVLink", bench_mavlink), ("DDS", bench_dds)):
                runs[name].append(bench(a.airframe, a.seconds, spin))
        for name, got in runs.items():
            rate = sorted(r for r, _ in got)[len(got) // 2]
            cpu = sorted(c for _, c in got)
            print(f"{name:8s} {label:28s} {rate:6.0f} control periods/s   plant CPU {cpu[len(cpu) // 2]:6.0f} µs "
                  f"per period (runs: {', '.join(f'{c:.0f}' for c in cpu)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
