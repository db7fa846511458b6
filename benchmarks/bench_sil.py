"""Full SIL loop per mission (issue #4 §7): offboard ⇄ UDP MAVLink ⇄ software Pixhawk ⇄ JSBSim at 1 kHz.

    python benchmarks/bench_sil.py [MISSION ...] [--wind SPEC] [--repeat N]

Prints, per mission: realtime_factor, control-loop latency p50/p99 (µs, from a state message's arrival
to its actuator message's send) and whether the mission's criteria passed. Goals here: ≥ 30× real time for
the quadrotor flip, latency p50 ≤ 150 µs and p99 ≤ 1 ms.

Each flight is a lockstep ping-pong of two processes that keep both cores of a small machine busy, so
its speed moves with whatever else runs there (and, on a virtual machine, on the host). ``--repeat N``
flies each mission N times and prints the median (and the best and worst real-time factor); run it on an
otherwise idle machine, one benchmark at a time.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ["quad_hover", "quad_rolling_flip_case1", "quad_rolling_flip_case2", "fw_level_flight",
           "fw_rolling_harrier", "fw_aggressive_turnaround"]


def fly(name: str, wind: str | None) -> tuple[dict | None, str]:
    with tempfile.TemporaryDirectory() as d:
        cmd = [sys.executable, "-m", "unicontrol_offboard", "fly", name, "--log-dir", d]
        if wind:
            cmd += ["--wind", wind]
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        try:
            return json.loads((Path(d) / "report.json").read_text()), ""
        except (OSError, ValueError):
            return None, f"no report (exit {proc.returncode}): {proc.stderr.strip()[-300:]}"


def host_reference_ms(n: int = 2_000_000) -> float:
    """Best of three of a fixed pure-Python loop, in ms: how fast this machine is right now, so that figures
    taken at different times (a shared or virtual machine drifts) can be compared by their ratio to it."""
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        acc = 0
        for i in range(n):
            acc += i
        best = min(best, time.perf_counter() - t0)
    return best * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("missions", nargs="*", default=DEFAULT)
    ap.add_argument("--wind", default=None)
    ap.add_argument("--repeat", type=int, default=1, help="flights per mission (medians are printed)")
    args = ap.parse_args()
    many = args.repeat > 1
    print(f"host reference: {host_reference_ms():.0f} ms for a 2M-step Python loop (best of 3; lower is faster)")
    print(f"{'mission':<26} {'rtf ×':>7} {'p50 µs':>8} {'p99 µs':>8} {'sim s':>7} {'wall s':>7}  result"
          + ("   rtf best/worst" if many else ""))
    for name in args.missions:
        reports = []
        for _ in range(max(1, args.repeat)):
            r, err = fly(name, args.wind)
            if r is None:
                print(f"{name:<26} {err}")
                continue
            reports.append(r)
        if not reports:
            continue
        med = statistics.median
        rtf = [r["realtime_factor"] for r in reports]
        passed = sum(r["passed"] for r in reports)
        result = ("pass" if passed == len(reports) else "FAIL") if not many else f"{passed}/{len(reports)} pass"
        print(f"{name:<26} {med(rtf):7.1f} {med(r['latency_us']['p50'] for r in reports):8.0f} "
              f"{med(r['latency_us']['p99'] for r in reports):8.0f} {med(r['sim_time_s'] for r in reports):7.2f} "
              f"{med(r['wall_time_s'] for r in reports):7.2f}  {result}"
              + (f"   {max(rtf):.1f}/{min(rtf):.1f}" if many else ""))


if __name__ == "__main__":
    main()
