"""Median and p99 time of one full control step (controller + allocation) per airframe (issue #2 §8).

    python benchmarks/bench_step.py [--steps N]

Goals on the project's 2-core machine: quadrotor ≤ 20 µs, agile fixed-wing ≤ 40 µs, tilt-wing QP ≤ 150 µs.
Each step uses a slowly varying, realistic state so the QP's active set changes now and then.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from unicontrol_offboard.airframe import KINDS, load_airframe
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.control import Reference, State, UnifiedController
from unicontrol_offboard.frames import q_from_euler, qmul

GOALS_US = {"quadrotor": 20.0, "agile_fixed_wing": 40.0, "tilt_wing": 150.0}


def states(kind: str, n: int, rate_sd: float = 0.3):
    rng = np.random.default_rng(0)
    hover = kind in ("quadrotor", "tilt_wing")  # the others fly level, thrust axis forward
    out = []
    for k in range(n):
        t = k * 0.005
        roll, pitch = 0.2 * math.sin(1.3 * t), (0.1 if hover else 0.15) * math.cos(0.7 * t)
        q = q_from_euler(roll, pitch, 0.3 * math.sin(0.2 * t))
        v = (0.5 * math.sin(t), 0.3, 0.1) if hover else (8.0 + math.sin(t), 0.3, 0.5)
        # plain Python floats, as the MAVLink link delivers them (numpy scalars are several times slower)
        p = tuple(float(x) for x in rng.normal(0, 0.5, 3) + (0, 0, -10))
        w = tuple(float(x) for x in rng.normal(0, rate_sd, 3))
        out.append(State(p_i=p, v_b=v, q=q, omega_b=w, time_s=t))
    return out


def bench(kind: str, steps: int, rate_sd: float = 0.3) -> tuple[float, float, float]:
    af = load_airframe(kind)
    ctl = UnifiedController(af)
    alloc = make_allocator(af)
    ref = Reference(p_i=(0.0, 0.0, -10.0))
    sts = states(kind, steps, rate_sd)  # winged airframes: level flight at ~8 m/s; others: near hover
    if rate_sd < 0.1:  # calm: the reference is near the attitude (a tracking error of about 1°)
        refs = [Reference(p_i=s.p_i, q=qmul(s.q, q_from_euler(0.02, -0.01, 0.015)), v_r=s.v_b) for s in sts]
    else:  # busy: a fixed reference, the state swinging 10-20° around it
        refs = [ref] * len(sts)
    dt = 0.005
    for s, ref in zip(sts[:500], refs):  # warm-up
        out = ctl.update(s, ref, dt)
        alloc.allocate(out.f_c, out.m_c, s.v_b, dt)
    times = np.empty(steps)
    saturated = 0
    clock = time.perf_counter_ns
    for i, (s, ref) in enumerate(zip(sts, refs)):
        t0 = clock()
        out = ctl.update(s, ref, dt)
        res = alloc.allocate(out.f_c, out.m_c, s.v_b, dt)
        times[i] = clock() - t0
        saturated += res.saturated
    return float(np.median(times)) / 1000.0, float(np.percentile(times, 99)) / 1000.0, saturated / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=20000)
    args = ap.parse_args()
    print(f"full step (controller + allocation), {args.steps} steps each; 'calm': tracking "
          f"errors of ~1° and body-rate noise 0.05 rad/s; 'busy': 10-20° errors, 0.3 rad/s (large moments, often saturating)")
    print(f"{'airframe':<18} {'case':<6} {'median µs':>10} {'p99 µs':>10} {'saturated':>10} {'goal µs':>9}")
    for kind in KINDS:
        for case, sd in (("calm", 0.05), ("busy", 0.3)):
            med, p99, sat = bench(kind, args.steps, sd)
            goal = GOALS_US.get(kind)
            verdict = "" if goal is None else ("  ok" if med <= goal else f"  MISSED by {med - goal:.1f} µs")
            print(f"{kind:<18} {case:<6} {med:10.2f} {p99:10.2f} {sat:10.0%} {goal if goal else '-':>9}{verdict}")


if __name__ == "__main__":
    main()
