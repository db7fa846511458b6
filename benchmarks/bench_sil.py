"""Full SIL loop per mission (issue #4 §7): offboard ⇄ UDP MAVLink ⇄ software Pixhawk ⇄ JSBSim at 1 kHz.

    python benchmarks/bench_sil.py [MISSION ...] [--wind SPEC]

Prints, per mission: realtime_factor, control-loop latency p50/p99 (µs, from a state message's arrival
to its actuator message's send) and whether the mission's criteria passed. Goals here: ≥ 30× real time for
the quadrotor flip, latency p50 ≤ 150 µs and p99 ≤ 1 ms.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ["quad_hover", "quad_rolling_flip_case1", "quad_rolling_flip_case2", "fw_level_flight",
           "fw_rolling_harrier", "fw_aggressive_turnaround"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("missions", nargs="*", default=DEFAULT)
    ap.add_argument("--wind", default=None)
    args = ap.parse_args()
    print(f"{'mission':<26} {'rtf ×':>7} {'p50 µs':>8} {'p99 µs':>8} {'sim s':>7} {'wall s':>7}  result")
    for name in args.missions:
        with tempfile.TemporaryDirectory() as d:
            cmd = [sys.executable, "-m", "unicontrol_offboard", "fly", name, "--log-dir", d]
            if args.wind:
                cmd += ["--wind", args.wind]
            proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            try:
                r = json.loads((Path(d) / "report.json").read_text())
            except (OSError, ValueError):
                print(f"{name:<26} no report (exit {proc.returncode}): {proc.stderr.strip()[-300:]}")
                continue
        lat = r["latency_us"]
        print(f"{name:<26} {r['realtime_factor']:7.1f} {lat['p50']:8.0f} {lat['p99']:8.0f} {r['sim_time_s']:7.2f} "
              f"{r['wall_time_s']:7.2f}  {'pass' if r['passed'] else 'FAIL'}")


if __name__ == "__main__":
    main()
