"""One flight-loop iteration without I/O, per airframe: the control step before the actuator message
(``ControlStep.update``: segment sequence, controller, allocation, record) and the log row after it
(``record.row_of`` and its CSV line, as ``FlightLog`` formats it).

    python benchmarks/bench_loop.py [--steps N]

The step's time adds to the control latency; the row's runs while the plant computes its next step. Compare
figures taken at different times by their ratio to the host reference line (as bench_sil.py prints it).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this tree's packages, not an installed copy

from bench_sil import host_reference_ms  # noqa: E402
from unicontrol_offboard.airframe import load_airframe  # noqa: E402
from unicontrol_offboard.control import State  # noqa: E402
from unicontrol_offboard.frames import q_from_euler  # noqa: E402
from unicontrol_offboard.missions.loader import load_mission  # noqa: E402
from unicontrol_offboard.runner.record import row_of  # noqa: E402
from unicontrol_offboard.runner.step import Command, ControlStep  # noqa: E402

CASES = (("quadrotor", "quad_hover"), ("agile_fixed_wing", "fw_level_flight"), ("tilt_wing", "quad_hover"))


def bench(airframe: str, mission: str, steps: int) -> tuple[float, float, float]:
    mission_, airframe_ = load_mission(mission), load_airframe(airframe)
    step = ControlStep(mission_, airframe_)
    rng = np.random.default_rng(0)
    hover = airframe != "agile_fixed_wing"
    t_step, t_row = np.empty(steps), np.empty(steps)
    clock = time.perf_counter_ns
    for k in range(steps):
        t = k * 0.005
        q = q_from_euler(0.1 * math.sin(t), (0.05 if hover else 0.15) * math.cos(0.7 * t), 0.2 * math.sin(0.2 * t))
        v = (0.3 * math.sin(t), 0.2, 0.1) if hover else (8.0 + math.sin(t), 0.3, 0.5)
        p = tuple(float(x) for x in rng.normal(0, 0.3, 3) + (0, 0, -10))
        w = tuple(float(x) for x in rng.normal(0, 0.1, 3))
        state = State(p, v, q, w, t)
        t0 = clock()
        out = step.update(t, state)
        t1 = clock()
        if not isinstance(out, Command):  # the mission is done: fly it again from here
            step = ControlStep(mission_, airframe_)
            t0 = clock()
            out = step.update(t, state)
            t1 = clock()
        out.record.latency_us = 100.0
        ",".join(map(str, row_of(out.record)))
        t_step[k], t_row[k] = t1 - t0, clock() - t1
    return float(np.median(t_step)) / 1e3, float(np.percentile(t_step, 99)) / 1e3, float(np.median(t_row)) / 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=5000, help="control steps per airframe (default 5000)")
    steps = ap.parse_args().steps
    print(f"host reference: {host_reference_ms():.0f} ms for a 2M-step Python loop (best of 3; lower is faster)")
    rows = [(airframe, mission, *bench(airframe, mission, steps)) for airframe, mission in CASES]
    print(f"{'airframe':<18} {'mission':<17} {'step p50 µs':>12} {'step p99 µs':>12} {'row p50 µs':>11}")
    for airframe, mission, med, p99, row in rows:
        print(f"{airframe:<18} {mission:<17} {med:12.1f} {p99:12.1f} {row:11.1f}")


if __name__ == "__main__":
    main()
