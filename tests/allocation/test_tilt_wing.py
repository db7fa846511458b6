"""Tilt-wing, Eq. (77)–(78): weighted least-norm QP with box limits (daqp), wing tilt γ prescribed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.tilt_wing import force_axis, rotate_with_wing, tilt_geometry
from unicontrol_offboard.control.types import NonFiniteInputError

from .conftest import airframe, assert_within_limits, modest_wrenches, random_wrenches, weight

ZERO = (0.0, 0.0, 0.0)
TILTS_DEG = (90.0, 60.0, 30.0, 0.0)


@pytest.fixture
def tw():
    return make_allocator(airframe("tilt_wing"))


def least_norm(alloc, f, m):
    """numpy closed form of min Σ (w_j x_j / s_j)² s.t. B x = w (no bounds)."""
    b = alloc.effectiveness_matrix(alloc.operating_point)
    w_inv = np.diag((alloc.scale / alloc.weights) ** 2)
    return w_inv @ b.T @ np.linalg.solve(b @ w_inv @ b.T, np.array([f, *m]))


@pytest.mark.parametrize("gamma_deg", TILTS_DEG)
def test_table1_axes_rotate_with_the_wing(gamma_deg):
    g = math.radians(gamma_deg)
    assert force_axis(g) == pytest.approx((math.cos(g), 0.0, -math.sin(g)))
    af = airframe("tilt_wing")
    d9, d10 = (s.forces[0].direction for s in af.surfaces)
    assert rotate_with_wing(d9, g) == pytest.approx((math.sin(g), 0.0, math.cos(g)), abs=1e-15)
    assert rotate_with_wing(d10, g) == pytest.approx((-math.sin(g), 0.0, -math.cos(g)), abs=1e-15)
    assert rotate_with_wing((0.0, 0.0, -1.0), g) == pytest.approx(force_axis(g), abs=1e-15)
    geom = tilt_geometry(af, g)
    r9 = af.surfaces[0].forces[0].position_m
    d = (math.sin(g), 0.0, math.cos(g))
    assert geom.surface_arm[0] == pytest.approx(np.cross(r9, d).tolist(), abs=1e-12)


def test_surface_moments_change_role_with_tilt(tw):
    """Hover (γ = 90°): d̂ along ±x behind the CG → both surfaces yaw (+z for positive deflection).
    Cruise (γ = 0°): d̂ along ±z → elevons: same-sign roll, opposite pitch."""
    i, j = tw.names.index("surface_left"), tw.names.index("surface_right")
    tw.set_tilt(math.pi / 2)
    b = tw.effectiveness_matrix(tw.hover_operating_point())
    assert b[3, i] > 0 and b[3, j] > 0 and b[1, i] == b[2, i] == b[1, j] == b[2, j] == 0
    tw.set_tilt(0.0)
    b = tw.effectiveness_matrix(tw.hover_operating_point())
    assert b[1, i] < 0 and b[1, j] < 0 and b[2, i] == pytest.approx(-b[2, j]) and b[2, i] != 0
    assert abs(b[3, i]) < 1e-12 and abs(b[3, j]) < 1e-12


def test_cached_unit_matrix_equals_effectiveness_at_any_tilt(tw):
    for g in np.linspace(0.0, math.pi / 2, 13):
        exact = tw.effectiveness_matrix(tw.unit_operating_point_at(float(g)))
        np.testing.assert_allclose(tw.unit_matrix(float(g)), exact, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("gamma_deg", TILTS_DEG)
def test_equals_unconstrained_least_norm_when_no_limit_active(tw, gamma_deg):
    tw.set_tilt(math.radians(gamma_deg))
    assert tw.force_axis_b == pytest.approx(force_axis(math.radians(gamma_deg)))
    for f, m in modest_wrenches(tw, 8, seed=int(gamma_deg)):
        f *= 0.8
        res = tw.allocate(f, m, ZERO, 0.01)
        assert res.feasible and not res.saturated
        x = np.array(res.variables)
        ref = least_norm(tw, f, m)
        np.testing.assert_allclose(x, ref, rtol=1e-7, atol=1e-9 * np.abs(ref).max())
        assert res.achieved_force == pytest.approx(f, rel=1e-9)


def test_limits_always_respected_for_random_wrenches(tw):
    rng = np.random.default_rng(11)
    n_infeasible = 0
    for f, m in random_wrenches(tw, 150, seed=4):
        tw.set_tilt(float(rng.uniform(0.0, math.pi / 2)))
        res = tw.allocate(f, m, (float(rng.uniform(0, 30)), 0.0, 0.0), 0.01)
        assert_within_limits(tw, res)
        assert all(math.isfinite(u) for u in res.signals)
        if not res.feasible:
            n_infeasible += 1
            assert res.saturated
        else:  # feasible: the wrench is met exactly
            assert res.achieved_force == pytest.approx(f, rel=1e-6, abs=1e-6 * weight(tw.airframe))
    assert 10 < n_infeasible < 150  # the sample has both kinds


def test_reports_infeasible_and_returns_best_achievable(tw):
    af = tw.airframe
    res = tw.allocate(2.0 * af.fc_max_n, ZERO, ZERO, 0.01)
    assert res.feasible is False and res.saturated
    assert res.achieved_force == pytest.approx(af.fc_max_n, rel=1e-6)  # all propellers at full speed
    assert all(n == pytest.approx(1.0, abs=1e-6) for n, u in zip(res.normalized, res.units) if u == "RPM")
    assert_within_limits(tw, res)


def test_infeasible_yaw_keeps_thrust_roll_pitch(tw):
    f, m = weight(tw.airframe), (800.0, -600.0, 1.0e5)  # yaw far beyond the surfaces + k_q authority
    res = tw.allocate(f, m, ZERO, 0.01)
    assert res.feasible is False
    assert res.achieved_force == pytest.approx(f, rel=1e-5)
    assert res.achieved_moment[0] == pytest.approx(800.0, rel=1e-4)
    assert res.achieved_moment[1] == pytest.approx(-600.0, rel=1e-4)
    assert 0 < res.achieved_moment[2] < 1.0e5
    # the surfaces give all the yaw they can
    for name in ("surface_left", "surface_right"):
        assert res.saturated_flags[res.names.index(name)]


def test_active_limit_changes_the_solution_but_keeps_the_wrench(tw):
    """Near-idle thrust: the least-norm solution would go below idle; the QP stays in the box and
    still meets the wrench (redundancy)."""
    af = tw.airframe
    p = af.propeller
    f = 8 * p.k_t(0) * (1.3 * p.idle_rpm) ** 2
    m = (12.0 * p.k_t(0) * p.idle_rpm ** 2, 0.0, 0.0)  # roll: least norm puts the right rotors below idle
    res = tw.allocate(f, m, ZERO, 0.01)
    assert res.feasible
    ref = least_norm(tw, f, m)
    assert np.min(ref[:8]) < p.idle_rpm ** 2  # unconstrained answer violates idle
    assert_within_limits(tw, res)
    assert res.achieved_force == pytest.approx(f, rel=1e-7)
    np.testing.assert_allclose(res.achieved_moment, m, rtol=1e-6, atol=1e-6 * abs(m[0]))
    assert any(res.saturated_flags)


def test_weights_are_data(tw):
    af = tw.airframe
    heavy_surfaces = make_allocator(af, weights=[1.0] * 8 + [50.0, 50.0])
    m = (0.0, 0.0, 300.0)
    a = tw.allocate(weight(af), m, ZERO, 0.01)
    b = heavy_surfaces.allocate(weight(af), m, ZERO, 0.01)
    assert abs(b.signals[8]) < 0.5 * abs(a.signals[8])  # expensive surfaces: less deflection
    assert b.achieved_moment[2] == pytest.approx(300.0, rel=1e-6)
    with pytest.raises(ValueError):
        make_allocator(af, weights=[1.0] * 9)


def test_set_tilt_validates(tw):
    with pytest.raises(NonFiniteInputError):
        tw.set_tilt(math.nan)
    with pytest.raises(ValueError):
        tw.set_tilt(math.radians(120.0))


def test_answer_stays_consistent_with_the_slipstream_it_makes(tw):
    """A wrench made by in-limit signals (53° tilt, 31 m/s): the least-norm QP alone turns motor 5 to idle,
    its surface loses slipstream and the loop settled with the yaw 22 % short, both surfaces at −30°.
    With the answer kept consistent with its own slipstream the wrench is met, in steady state and after
    a step in the 200 Hz loop."""
    tw.set_tilt(math.radians(52.90438839523571))
    v_b = (19.129003427524534, -0.8875549221578649, -24.49775951724996)
    f, m = 6337.53926478, (2300.33038995, 3396.06699857, -1693.30410608)
    res = tw.steady_state(f, m, v_b)
    assert res.feasible and res.achieved_force == pytest.approx(f, rel=1e-9)
    np.testing.assert_allclose(res.achieved_moment, m, rtol=1e-9)
    tw.reset()
    for _ in range(200):
        tw.allocate(f, ZERO, v_b, 0.005)
    for _ in range(600):
        res = tw.allocate(f, m, v_b, 0.005)
    assert res.feasible
    np.testing.assert_allclose(res.achieved_moment, m, rtol=1e-9)
