"""Properties of every airframe's allocation (issue 15 §1), on seeded random cases.

1. A wrench made by in-limit actuator values is reproduced. The wrench is evaluated, here and for the
   answer, at the *steady* operating point of the signals — J from each propeller's own speed (Eq. 59 at
   a constant command), every slipstream that of the thrust washing it (Eq. 61, floored, filter settled)
   — with the allocator's one effectiveness function. Tolerance: 1e-9 of each axis's value (at least
   1e-3 of its authority). The quadrotor, flapping-wing and tilt-wing answers are direct (an inverse or a
   QP); the agile fixed-wing and tailsitter depend on their slipstream and advance ratio, so their
   answer is ``steady_state``'s repeated allocation, which stops when the signals change by < 1e-10
   relative, and whose filter settles by e^(−ζω·2 s) ≈ 2e-8 per step: both are far below 1e-9 once the
   operating point is consistent, so the same tolerance holds for them.
2. For any wrench — huge, tiny, zero, negative force — every signal stays within its limits, nothing is
   NaN, in the 200 Hz loop and in steady state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.actuators import advance_ratio, hover_slipstream_floor, slipstream_speed
from unicontrol_offboard.allocation.base import OperatingPoint
from unicontrol_offboard.frames import GRAVITY_M_S2

from .conftest import KINDS, airframe, assert_within_limits, moment_authority

CASES = 300
REL_TOL = 1e-9


def steady_operating_point(alloc, signals, v_b) -> OperatingPoint:
    """The operating point the signals settle to at body velocity ``v_b`` (independent of the allocator's
    own bookkeeping: public actuator models only)."""
    af, names = alloc.airframe, alloc.names
    p, fl = af.propeller, af.flapper
    speed = math.sqrt(sum(v * v for v in v_b))
    v_bl = sum(v * c for v, c in zip(v_b, alloc.force_axis_b))
    j, thrust = {}, {}
    for r in af.rotors:
        u = signals[names.index(r.name)]
        j[r.name] = advance_ratio(speed, u, p.radius_m, p.j_max) if len(p.k_t_poly) > 1 else 0.0
        thrust[r.name] = p.k_t(j[r.name]) * u * u
    n_thr = len(af.rotors) or 1
    v_s = []
    for s in af.surfaces:
        if s.slipstream_rotor is not None:
            t, area = thrust[s.slipstream_rotor], p.disk_area_m2
        else:
            t, area = fl.g(signals[names.index(fl.name)]), math.pi * fl.stroke_radius_m ** 2
        floor = hover_slipstream_floor(af.mass_kg, n_thr, area, GRAVITY_M_S2)
        v_s.append(max(floor, slipstream_speed(v_bl, t, area)))
    return OperatingPoint(tuple(j[r.name] for r in af.rotors), tuple(v_s), alloc.unit_operating_point().gamma_rad)


def steady_wrench(alloc, signals, v_b) -> np.ndarray:
    op = steady_operating_point(alloc, signals, v_b)
    return alloc.effectiveness_matrix(op) @ np.array(alloc.variables(signals))


def random_in_limit_signals(alloc, rng) -> list[float]:
    af, out = alloc.airframe, []
    for name in alloc.names:
        if any(r.name == name for r in af.rotors):
            out.append(float(rng.uniform(af.propeller.idle_rpm, af.propeller.max_rpm)))
        elif af.flapper is not None and name == af.flapper.name:
            out.append(float(rng.uniform(af.flapper.min_hz, af.flapper.max_hz)))
        else:
            s = next(s for s in af.surfaces if s.name == name)
            out.append(float(rng.uniform(-s.max_deflection_deg, s.max_deflection_deg)))
    return out


def random_velocity(alloc, rng) -> tuple[float, float, float]:
    """Along f̂_b 0-15 m/s (tilt-wing 0-40 m/s) plus up to 2 m/s sideways and vertical."""
    top = 40.0 if alloc.kind == "tilt_wing" else 15.0
    along = rng.uniform(0.0, top) * np.array(alloc.force_axis_b)
    return tuple(float(v) for v in along + rng.uniform(-2.0, 2.0, 3))


def axis_scale(alloc) -> np.ndarray:
    return np.array([alloc.airframe.fc_max_n, *moment_authority(alloc)])


@pytest.mark.parametrize("kind", KINDS)
def test_wrench_from_in_limit_signals_is_reproduced(kind):
    alloc = make_allocator(airframe(kind))
    rng = np.random.default_rng(15)
    floor = 1e-3 * axis_scale(alloc)
    worst = 0.0
    for case in range(CASES):
        if kind == "tilt_wing":
            alloc.set_tilt(float(rng.uniform(0.0, math.pi / 2)))
        v_b = random_velocity(alloc, rng)
        w = steady_wrench(alloc, random_in_limit_signals(alloc, rng), v_b)
        res = alloc.steady_state(float(w[0]), tuple(float(v) for v in w[1:]), v_b)
        got = steady_wrench(alloc, res.signals, v_b)
        err = np.max(np.abs(got - w) / np.maximum(np.abs(w), floor))
        assert err <= REL_TOL, f"case {case}: wrench {w} gave {got} (signals {res.signals})"
        reported = np.array([res.achieved_force, *res.achieved_moment])
        assert np.max(np.abs(reported - w) / np.maximum(np.abs(w), floor)) <= REL_TOL, f"case {case}"
        if kind == "tilt_wing":  # redundant: the least-norm answer may rest on a limit, the wrench is met
            assert res.feasible, f"case {case}"
        else:
            assert not res.saturated, f"case {case}"
        worst = max(worst, err)
    assert worst <= REL_TOL


def wild_wrenches(alloc, rng, n: int):
    """Forces and moments from 1e-12 to 1e12 times their scale, either sign, plus exact zeros."""
    scale = axis_scale(alloc)
    out = [(0.0, (0.0, 0.0, 0.0)), (-1.0e12, (0.0, 0.0, 0.0)), (1.0e12, (1e12, -1e12, 1e12)),
           (1e-300, (1e-300, 0.0, -1e-300)), (0.0, tuple(float(v) for v in 1e9 * scale[1:]))]
    for _ in range(n):
        mag = 10.0 ** rng.uniform(-12.0, 12.0, 4) * rng.choice([-1.0, 1.0], 4) * rng.integers(0, 2, 4)
        w = mag * scale
        out.append((float(w[0]), tuple(float(v) for v in w[1:])))
    return out


def assert_sane(alloc, res) -> None:
    assert_within_limits(alloc, res)
    for u, z, unit in zip(res.signals, res.normalized, res.units):
        assert math.isfinite(u) and math.isfinite(z)
        assert (-1.0 - 1e-12 <= z <= 1.0 + 1e-12) if unit == "deg" else (-1e-12 <= z <= 1.0 + 1e-12)
    assert all(math.isfinite(v) for v in (res.achieved_force, *res.achieved_moment))


@pytest.mark.parametrize("kind", KINDS)
def test_any_wrench_keeps_every_signal_in_its_limits(kind):
    alloc = make_allocator(airframe(kind))
    rng = np.random.default_rng(16)
    for f, m in wild_wrenches(alloc, rng, 150):
        v_b = random_velocity(alloc, rng)
        assert_sane(alloc, alloc.allocate(f, m, v_b, 0.005))
    for f, m in wild_wrenches(alloc, rng, 30):
        assert_sane(alloc, alloc.steady_state(f, m, random_velocity(alloc, rng)))
