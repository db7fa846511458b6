"""Actuator models of Sect. 4.1: Eq. (58)–(62) and the slipstream filter."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from unicontrol_offboard.airframe import RHO_SEA_LEVEL_KG_M3
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.actuators import SecondOrderLowPass, advance_ratio, hover_slipstream_floor, \
    propeller_thrust, slipstream_speed, speed_for_thrust, step_response, thrust_is_monotone
from unicontrol_offboard.frames import GRAVITY_M_S2

from .conftest import airframe


# ---------------------------------------------------------------------------------- filter
def test_filter_step_response_matches_continuous_for_irregular_dt():
    rng = np.random.default_rng(3)
    filt = SecondOrderLowPass(2.0, 0.707, value=0.0)
    t = 0.0
    worst = 0.0
    while t < 3.0:
        dt = float(rng.uniform(0.001, 0.050))
        y = filt.step(1.0, dt)
        t += dt
        worst = max(worst, abs(y - step_response(t, 2.0, 0.707)))
    assert worst < 1e-12
    assert abs(filt.y - 1.0) < 1e-6  # settles at unit DC gain


def test_filter_rate_state_matches_derivative_of_step_response():
    filt = SecondOrderLowPass()
    filt.step(1.0, 0.1)
    h = 1e-6
    numeric = (step_response(0.1 + h) - step_response(0.1 - h)) / (2 * h)
    assert filt.ydot == pytest.approx(numeric, rel=1e-6)


def test_filter_same_state_whatever_the_step_sizes():
    a, b = SecondOrderLowPass(value=3.0), SecondOrderLowPass(value=3.0)
    for _ in range(50):
        a.step(7.0, 0.001)
    for _ in range(5):
        b.step(7.0, 0.010)
    assert a.y == pytest.approx(b.y, abs=1e-12)
    assert a.ydot == pytest.approx(b.ydot, abs=1e-10)


def test_filter_overshoot_and_frequency_as_specified():
    filt = SecondOrderLowPass(2.0, 0.707)
    ys = [filt.step(1.0, 0.001) for _ in range(2000)]
    peak = max(ys)
    # ζ = 0.707 → overshoot exp(-πζ/√(1-ζ²)) = 4.33 %; peak at π/ω_d
    assert peak - 1.0 == pytest.approx(math.exp(-math.pi * 0.707 / math.sqrt(1 - 0.707 ** 2)), rel=1e-3)
    t_peak = (ys.index(peak) + 1) * 0.001
    assert t_peak == pytest.approx(math.pi / (2 * math.pi * 2.0 * math.sqrt(1 - 0.707 ** 2)), abs=0.0015)


@pytest.mark.parametrize("dt", [0.001, 0.005, 0.02, 0.05, 0.5, 10.0])
def test_filter_stable_and_bounded_for_any_dt(dt):
    filt = SecondOrderLowPass()
    ys = [filt.step(1.0 if k % 7 < 3 else -1.0, dt) for k in range(2000)]
    assert all(math.isfinite(y) and abs(y) < 1.1 for y in ys)


@pytest.mark.parametrize("zeta", [1.0, 1.5])
def test_filter_critically_and_over_damped_do_not_overshoot(zeta):
    filt = SecondOrderLowPass(2.0, zeta)
    ys = [filt.step(1.0, 0.002) for _ in range(3000)]
    assert max(ys) <= 1.0 + 1e-12
    assert ys[-1] == pytest.approx(1.0, abs=1e-6)


# ---------------------------------------------------------------------------------- propeller
def test_advance_ratio_eq59_and_bound():
    r = 0.127
    assert advance_ratio(10.0, 6000.0, r, 0.5) == pytest.approx(10.0 / (2 * r * 100.0))
    assert advance_ratio(100.0, 1000.0, r, 0.5) == 0.5  # bounded above
    assert advance_ratio(0.0, 5000.0, r, 0.5) == 0.0
    assert advance_ratio(5.0, 0.0, r, 0.5) == 0.5  # stopped propeller in moving air
    js = [advance_ratio(v, 4000.0, r, 0.5) for v in np.linspace(0, 60, 50)]
    assert all(0.0 <= j <= 0.5 for j in js) and js == sorted(js)


def test_fixed_wing_j_is_that_of_its_own_speed_at_a_constant_command():
    af = airframe("agile_fixed_wing")
    alloc = make_allocator(af)
    v = (12.0, 0.0, 0.0)
    r1 = alloc.allocate(3.0, (0.0, 0.0, 0.0), v, 0.005)
    r2 = alloc.allocate(3.0, (0.0, 0.0, 0.0), v, 0.005)
    j_expected = min(0.5, 12.0 / (2 * af.propeller.radius_m * r1.signals[0] / 60.0))
    assert alloc.operating_point.j[0] == pytest.approx(j_expected)
    assert propeller_thrust(af.propeller, r2.signals[0], j_expected) == pytest.approx(3.0)
    # thrust loss with speed: more RPM for the same force than at rest
    assert r2.signals[0] > math.sqrt(3.0 / af.propeller.k_t(0.0))


@pytest.mark.parametrize("poly", [(2.245e-7, -2.212e-7, -1.439e-7), (2.245e-7, -2.212e-7, -1.439e-7, 3.0e-8),
                                  (2.245e-7, -1.0e-7)])
def test_speed_for_thrust_inverts_eq58a_with_its_own_advance_ratio(poly):
    """Closed form (degree ≤ 2) and bisection (cubic) agree with Eq. (58a) at J from the speed found."""
    prop = dataclasses.replace(airframe("agile_fixed_wing").propeller, k_t_poly=poly)
    assert thrust_is_monotone(prop)
    rng = np.random.default_rng(5)
    for _ in range(300):
        speed, rpm = float(rng.uniform(0.0, 30.0)), float(rng.uniform(200.0, 9000.0))
        thrust = propeller_thrust(prop, rpm, advance_ratio(speed, rpm, prop.radius_m, prop.j_max))
        assert speed_for_thrust(prop, thrust, speed) == pytest.approx(rpm, rel=1e-12)
    assert speed_for_thrust(prop, 0.0, 5.0) == 0.0 and speed_for_thrust(prop, -1.0, 5.0) == 0.0


def test_a_thrust_that_falls_with_speed_is_rejected():
    """k_t(J) = (1 − 6 J) k: 2 k_t − J k_t' = 2 − 6 J < 0 past J = 1/3, so a thrust has two speeds."""
    af = airframe("agile_fixed_wing")
    prop = dataclasses.replace(af.propeller, k_t_poly=(2.0e-7, -1.2e-6))
    assert not thrust_is_monotone(prop)
    with pytest.raises(ValueError, match="rises with"):
        make_allocator(dataclasses.replace(af, propeller=prop))


# ---------------------------------------------------------------------------------- slipstream
def test_slipstream_eq61_and_hover_floor():
    a = math.pi * 0.127 ** 2
    assert slipstream_speed(3.0, 4.0, a) == pytest.approx(math.sqrt(9.0 + 8.0 / (RHO_SEA_LEVEL_KG_M3 * a)))
    assert slipstream_speed(0.0, -1.0, a) == 0.0
    floor = hover_slipstream_floor(0.45, 1, a, GRAVITY_M_S2)
    assert floor == pytest.approx(math.sqrt(2 * 0.45 * GRAVITY_M_S2 / (RHO_SEA_LEVEL_KG_M3 * a)))


def test_allocator_slipstream_is_floored_at_hover_value():
    af = airframe("agile_fixed_wing")
    alloc = make_allocator(af)
    floor = hover_slipstream_floor(af.mass_kg, 1, af.propeller.disk_area_m2, GRAVITY_M_S2)
    for _ in range(400):  # idle thrust at rest: raw slipstream far below the hover value
        alloc.allocate(0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.01)
        assert min(alloc.operating_point.v_s) >= floor
    assert alloc.operating_point.v_s[0] == pytest.approx(floor)


def test_allocator_slipstream_follows_filtered_thrust_step():
    """A thrust step changes v_s as the 2 Hz / 0.707 step response, with the actual (irregular) dt."""
    af = airframe("agile_fixed_wing")
    alloc = make_allocator(af)
    area, vx = af.propeller.disk_area_m2, 5.0
    v_b = (vx, 0.0, 0.0)
    f0, f1 = 4.0, 7.0  # both above the hover-slipstream floor, below full thrust at 5 m/s
    alloc.steady_state(f0, (0.0, 0.0, 0.0), v_b)
    vs0 = alloc.operating_point.v_s[0]
    assert vs0 == pytest.approx(slipstream_speed(vx, f0, area), rel=1e-9)
    vs1 = slipstream_speed(vx, f1, area)
    rng = np.random.default_rng(5)
    alloc.allocate(f1, (0.0, 0.0, 0.0), v_b, 0.005)  # first command of f1 (input held from here on)
    t = 0.0
    for _ in range(150):
        dt = float(rng.uniform(0.001, 0.05))
        res = alloc.allocate(f1, (0.0, 0.0, 0.0), v_b, dt)
        t += dt
        assert res.achieved_force == pytest.approx(f1, rel=1e-9)
        expected = vs0 + (vs1 - vs0) * step_response(t)
        assert alloc.operating_point.v_s[0] == pytest.approx(expected, rel=1e-9)


# ---------------------------------------------------------------------------------- flapping
def test_flapping_map_monotone_and_invertible():
    fl = airframe("flapping_wing").flapper
    freqs = np.linspace(fl.min_hz, fl.max_hz, 200)
    thrusts = [fl.g(f) for f in freqs]
    assert all(b > a for a, b in zip(thrusts, thrusts[1:]))
    for f in freqs:
        assert fl.g_inv(fl.g(f)) == pytest.approx(f, abs=1e-12)
    for t in np.linspace(0.0, fl.g(fl.max_hz), 50):
        assert fl.g(fl.g_inv(t)) == pytest.approx(t, abs=1e-15)
