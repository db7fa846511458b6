"""State → actuator latency through the vehicle links, DDS beside MAVLink, in one run.

    python benchmarks/bench_dds_link.py [--steps N] [--rate-hz R]

* **DDS**: DdsLink (quadrotor, direct_actuator) against the scripted PX4 peer of the tests
  (tests/link/dds/px4_peer.py --lockstep) in another process: each ActuatorMotors → the next VehicleOdometry.
* **MAVLink**: the Session over UDP against the software Pixhawk (python -m plant, quadrotor on the ground,
  lockstep), as the embedded SIL runs it.

Both loops are the runner's: ``ev = wait_state(); sent = send_actuators(u)``; the latency is
``sent - ev.arrival_ns`` (the link's own share of a control step: taking the state, building and writing
the setpoint), the step rate is steps per wall second (includes the peer). For DDS the send is split into
its writes (OffboardControlMode, ActuatorMotors, the land-detector VehicleThrustSetpoint) to show where the
time goes. (The full SIL over DDS waits for the software Pixhawk's DDS face, branch ddsplant.)
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from px4dds.config import loopback_uri, pick_free_domain  # noqa: E402

os.environ.setdefault("CYCLONEDDS_URI", loopback_uri())


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q / 100.0 * len(xs)))]


def run_loop(link, steps: int, n: int) -> dict:
    lat, t0 = [], None
    for k in range(steps + 50):
        ev = link.wait_state(2.0)
        if ev is None:
            raise RuntimeError(f"state gap after {k} steps")
        sent = link.send_actuators([0.05] * n)
        if k == 50:
            t0 = time.perf_counter()
        if k >= 50:
            lat.append((sent - ev.arrival_ns) / 1000.0)
    wall = time.perf_counter() - t0
    return {"p50_us": statistics.median(lat), "p99_us": pct(lat, 99), "steps_per_s": steps / wall}


def bench_dds(steps: int, rate_hz: float, land_thrust: bool = True) -> dict:
    from unicontrol_offboard.airframe import load_airframe
    from unicontrol_offboard.link.dds import DdsLink

    domain = pick_free_domain(start=150)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    peer = subprocess.Popen([sys.executable, "-m", "tests.link.dds.px4_peer", str(domain), "1.16", "--lockstep",
                             "--loss-s", "5"], cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert peer.stdout.readline().strip() == "READY"
        t = time.perf_counter()
        link = DdsLink(f"dds://{domain}", load_airframe("quadrotor"), control_rate_hz=rate_hz,
                       land_detector_thrust=land_thrust)
        t_open = time.perf_counter() - t
        with link:
            t = time.perf_counter()
            link.connect(timeout_s=10)
            t_connect = time.perf_counter() - t
            link.request_streams(rate_hz, check_s=0.0)
            result = run_loop(link, steps, 4)
            result.update(open_s=t_open, connect_s=t_connect, writes=_dds_write_costs(link))
        return result
    finally:
        peer.terminate()
        peer.wait(10)


def _dds_write_costs(link, n: int = 2000) -> dict:
    """Mean µs per write of each topic the direct_actuator setpoint consists of (what send_actuators costs)."""
    ms = link.dds_url.message_set
    out = {}
    samples = {"offboard_control_mode": ms.idl("offboard_control_mode")(timestamp=1, direct_actuator=True),
               "actuator_motors": ms.idl("actuator_motors")(timestamp=1, control=[0.1] * 4 + [float("nan")] * 8),
               "vehicle_thrust_setpoint": ms.idl("vehicle_thrust_setpoint")(timestamp=1, xyz=[0, 0, -0.5])}
    for key, sample in samples.items():
        t = time.perf_counter()
        for _ in range(n):
            link.core.write(key, sample)
        out[key + "_us"] = (time.perf_counter() - t) / n * 1e6
    cls = ms.idl("actuator_motors")
    t = time.perf_counter()
    for _ in range(n):
        cls(timestamp=1, timestamp_sample=1, control=[0.1] * 12)
    out["construct_actuator_motors_us"] = (time.perf_counter() - t) / n * 1e6
    return out


def bench_mavlink(steps: int, rate_hz: float, tmp: Path) -> dict:
    from unicontrol_offboard.link import Session
    from unicontrol_offboard.runner.sil import SilPlant

    link = Session.open("udp://127.0.0.1:0", control_rate_hz=rate_hz)
    plant = SilPlant("quadrotor", link.transport.local_address[1], seed=1, wind="none", initial="ground", sets={},
                     log_path=tmp / "plant.log").start()
    try:
        with link:
            link.connect(timeout_s=20)
            link.request_streams(rate_hz=rate_hz)
            return run_loop(link, steps, 4)
    finally:
        plant.stop()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--rate-hz", type=float, default=200.0)
    args = ap.parse_args()
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        rows = {"DDS (direct_actuator + land-detector thrust)": bench_dds(args.steps, args.rate_hz),
                "DDS (direct_actuator only)": bench_dds(args.steps, args.rate_hz, land_thrust=False),
                "MAVLink over UDP (software Pixhawk)": bench_mavlink(args.steps, args.rate_hz, Path(tmp))}
    print(f"state -> actuator through the link, {args.steps} lockstep steps, peer in another process")
    print(f"{'link':48s} {'p50 us':>8s} {'p99 us':>8s} {'steps/s':>8s}")
    for name, r in rows.items():
        print(f"{name:48s} {r['p50_us']:8.1f} {r['p99_us']:8.1f} {r['steps_per_s']:8.0f}")
    d = rows["DDS (direct_actuator + land-detector thrust)"]
    print(f"DDS link: open {d['open_s']:.2f} s (participant + {len(d['writes'])}+ endpoints), connect "
          f"{d['connect_s']:.2f} s (discovery + first VehicleStatus)")
    print("DDS write costs (us each): " + ", ".join(f"{k} {v:.1f}" for k, v in d["writes"].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
