"""Median and p99 time of one ``allocate()`` call per airframe (allocation only; issue #2 §8).

    python benchmarks/bench_allocation.py [--calls N]

Each airframe gets a slowly varying, realistic command sequence at the 200 Hz control period: force
near the hover (or cruise) value, moments sweeping ±15 % of the airframe's authority, a varying body
velocity. A second run per airframe sweeps the moments to 1.2× authority so that most calls saturate
(desaturation / best-achievable QP path). The tilt-wing is also measured with γ changing every call. ``measure_ns`` and ``summary_us`` are reusable by
a combined controller + allocation benchmark.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Callable

import numpy as np

from unicontrol_offboard.airframe import KINDS, load_airframe
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.frames import GRAVITY_M_S2

DT_S = 0.005  # 200 Hz, Sect. 5.2.1


def measure_ns(step: Callable[[int], object], calls: int, warmup: int = 1000) -> np.ndarray:
    """Run ``step(i)`` ``warmup`` times untimed, then ``calls`` times, each timed with perf_counter_ns."""
    for i in range(warmup):
        step(i)
    clock = time.perf_counter_ns
    out = np.empty(calls)
    for i in range(calls):
        t0 = clock()
        step(i)
        out[i] = clock() - t0
    return out


def summary_us(times_ns: np.ndarray) -> tuple[float, float]:
    """(median, p99) in µs."""
    return float(np.median(times_ns)) / 1e3, float(np.percentile(times_ns, 99)) / 1e3


def command_sequence(alloc, n: int, moment_fraction: float = 0.15):
    """(f_c, m_c, v_b) per call, as tuples of floats."""
    af = alloc.airframe
    b = alloc.effectiveness_matrix(alloc.hover_operating_point())
    auth = np.abs(b[1:]) @ ((np.array(alloc.hi) - np.array(alloc.lo)) / 2.0)
    w = af.mass_kg * GRAVITY_M_S2
    cruise = af.kind in ("agile_fixed_wing", "flapping_wing")
    seq = []
    for k in range(n):
        t = k * DT_S
        f = (0.4 if cruise else 1.0) * w * (1.0 + 0.1 * math.sin(0.9 * t))
        m = tuple(float(moment_fraction * a * math.sin(w_ * t + ph)) for a, w_, ph in zip(auth, (2.1, 1.7, 0.6), (0.0, 1.0, 2.0)))
        v = (8.0 + math.sin(0.3 * t), 0.3 * math.cos(t), 0.2) if cruise else (0.5 * math.sin(0.2 * t), 0.2, 0.1)
        seq.append((f, m, v))
    return seq


def bench(kind: str, calls: int, vary_tilt: bool = False, moment_fraction: float = 0.15
          ) -> tuple[float, float, float]:
    """(median µs, p99 µs, fraction of saturated calls)."""
    alloc = make_allocator(load_airframe(kind))
    seq = command_sequence(alloc, calls, moment_fraction)
    n = len(seq)
    allocate = alloc.allocate
    saturated = [0]
    if vary_tilt:
        tilts = [math.radians(45.0 + 40.0 * math.sin(0.05 * k)) for k in range(n)]

        def step(i: int) -> None:
            f, m, v = seq[i % n]
            alloc.set_tilt(tilts[i % n])
            saturated[0] += allocate(f, m, v, DT_S).saturated
    else:
        def step(i: int) -> None:
            f, m, v = seq[i % n]
            saturated[0] += allocate(f, m, v, DT_S).saturated

    times = measure_ns(step, calls)
    med, p99 = summary_us(times)
    return med, p99, saturated[0] / (calls + 1000)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--calls", type=int, default=20000)
    args = ap.parse_args()
    print(f"allocate() per call, {args.calls} calls each after 1000 warm-up, dt = {DT_S * 1e3:g} ms")
    print(f"{'airframe':<28} {'median µs':>10} {'p99 µs':>10} {'saturated':>10}")
    rows = [(k, False, 0.15) for k in KINDS] + [("tilt_wing", True, 0.15)] + [(k, False, 1.2) for k in KINDS]
    for kind, vary, frac in rows:
        med, p99, sat = bench(kind, args.calls, vary, frac)
        label = kind + (" (γ varying)" if vary else "") + (" (saturating)" if frac > 1 else "")
        print(f"{label:<28} {med:10.2f} {p99:10.2f} {sat:9.1%}")


if __name__ == "__main__":
    main()
