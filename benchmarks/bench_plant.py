"""Plant physics throughput at 1 kHz, measured (never asserted).

    python benchmarks/bench_plant.py [--seconds 3]

For each airframe, in flight (quadrotor hovering, fixed-wing at its 9 m/s cruise trim), prints
physics steps per second for:
  bare JSBSim   fdm.run() only (the floor the plant adds to);
  step          plant.step() (sensor events, GPS, wind gusts due; no sample built);
  step+sensors  plant.step() + plant.sensors every step (a HIL_SENSOR per physics step);
  +truth        as above + plant.truth every step (HIL_STATE_QUATERNION per step, worst case);
  turbulence    step+sensors with wind "steady:3:0:0+turb:6+gust:2".
Goals (issue 3, sect. 7): >= 50 000 steps/s quadrotor, >= 30 000 fixed-wing, sensors on.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from plant.physics.model import Plant, PlantConfig  # noqa: E402

HOVER = [0.4163] * 4


def make(airframe: str, wind: str = "none") -> Plant:
    if airframe == "quadrotor":
        p = Plant(PlantConfig(airframe=airframe, initial="air:200:0", wind=wind))
        p.set_actuators(HOVER, True)
    else:
        p = Plant(PlantConfig(airframe=airframe, initial="air:200:9", wind=wind))
        p.set_actuators(p.trim.controls, True)
    return p


def rate(fn, seconds: float) -> float:
    n, t0 = 0, time.perf_counter()
    while True:
        fn(1000)
        n += 1000
        dt = time.perf_counter() - t0
        if dt >= seconds:
            return n / dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=3.0, help="measuring time per case")
    args = ap.parse_args()
    print(f"plant physics at 1 kHz, {args.seconds:g} s per case (steps per second)")
    for airframe, goal in (("quadrotor", 50_000), ("agile_fixed_wing", 30_000)):
        p = make(airframe)
        run = p.fdm.run

        def bare(n):
            for _ in range(n):
                run()

        def step(n, p=p):
            s = p.step
            for _ in range(n):
                s()

        def step_sensors(n, p=p):
            s = p.step
            for _ in range(n):
                s()
                p.sensors

        def step_all(n, p=p):
            s = p.step
            for _ in range(n):
                s()
                p.sensors
                p.truth

        rows = [("bare JSBSim", rate(bare, args.seconds))]
        p = make(airframe)
        rows.append(("step", rate(lambda n: step(n, p), args.seconds)))
        p = make(airframe)
        rows.append(("step+sensors", rate(lambda n: step_sensors(n, p), args.seconds)))
        p = make(airframe)
        rows.append(("+truth", rate(lambda n: step_all(n, p), args.seconds)))
        p = make(airframe, "steady:3:0:0+turb:6+gust:2")
        rows.append(("turbulence", rate(lambda n: step_sensors(n, p), args.seconds)))
        for name, r in rows:
            mark = "  (goal %d: %s)" % (goal, "met" if r >= goal else "NOT met") if name == "step+sensors" else ""
            print(f"  {airframe:17s} {name:13s} {r:9.0f}{mark}")


if __name__ == "__main__":
    main()
