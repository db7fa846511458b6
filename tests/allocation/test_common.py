"""What every airframe's allocator must do (all five airframes)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard.allocation import ALLOCATORS, AllocationResult, make_allocator
from unicontrol_offboard.control.types import NonFiniteInputError

from .conftest import KINDS, airframe, assert_within_limits, modest_wrenches, random_wrenches

ZERO = (0.0, 0.0, 0.0)


def test_registry_covers_every_airframe_kind():
    assert set(ALLOCATORS) == set(KINDS)
    for kind in KINDS:
        assert make_allocator(airframe(kind)).kind == kind


def test_round_trip_when_no_limit_is_active(alloc):
    """effectiveness(allocate(w)) = w, with B taken from the allocator's one effectiveness function."""
    v_b = (0.0, 0.0, 0.0)
    for f, m in modest_wrenches(alloc, 12):
        res = alloc.steady_state(f, m, v_b)
        assert not res.saturated and not any(res.saturated_flags)
        b = alloc.effectiveness_matrix(alloc.operating_point)
        w = b @ np.array(alloc.variables(res.signals))
        scale = np.array([f, *([max(abs(v) for v in m)] * 3)])
        np.testing.assert_allclose(w, [f, *m], rtol=0, atol=1e-9 * scale.max())
        assert res.achieved_force == pytest.approx(f, rel=1e-9)
        np.testing.assert_allclose(res.achieved_moment, m, rtol=1e-7, atol=1e-12 * scale.max())


def test_round_trip_every_step_not_only_settled(alloc):
    """The same holds at every step of a changing command (filters moving, J changing)."""
    v_b = (2.0, 0.5, -0.3)
    for f, m in modest_wrenches(alloc, 30, seed=7, moment_fraction=0.03):
        res = alloc.allocate(f, m, v_b, 0.005)
        assert not res.saturated
        assert res.achieved_force == pytest.approx(f, rel=1e-9)
        np.testing.assert_allclose(res.achieved_moment, m, rtol=1e-7, atol=1e-12 * f)


def test_limits_always_respected_and_normalisation_in_range(alloc):
    for f, m in random_wrenches(alloc, 60):
        res = alloc.allocate(f, m, (3.0, 0.0, 0.0), 0.01)
        assert_within_limits(alloc, res)
        for u, n, unit in zip(res.signals, res.normalized, res.units):
            assert math.isfinite(u) and math.isfinite(n)
            if unit == "deg":
                assert -1.0 - 1e-12 <= n <= 1.0 + 1e-12
            else:
                assert -1e-12 <= n <= 1.0 + 1e-12


def test_achieved_is_the_effectiveness_applied_to_the_limited_signals(alloc):
    """Saturated or not, the achieved wrench is B(op) x of the signals sent, B from the one function."""
    for f, m in random_wrenches(alloc, 40, seed=9):
        res = alloc.allocate(f, m, (4.0, 0.0, 1.0), 0.01)
        b = np.array(alloc.effectiveness(alloc.operating_point))
        w = b @ np.array(alloc.variables(res.signals))
        ach = np.array([res.achieved_force, *res.achieved_moment])
        np.testing.assert_allclose(ach, w, rtol=1e-9, atol=1e-9 * np.abs(w).max())


def test_column_scaling_factorisation_matches_effectiveness(alloc):
    """B(op) = B(unit op) · diag(s(op)) — what the fast inverses and the QP rely on."""
    assert alloc.separable
    rng = np.random.default_rng(4)
    b1 = alloc.effectiveness_matrix(alloc.unit_operating_point())
    for _ in range(10):
        op = type(alloc.operating_point or alloc.unit_operating_point())(
            tuple(rng.uniform(0.0, 0.5, len(alloc.airframe.rotors))),
            tuple(rng.uniform(3.0, 40.0, len(alloc.airframe.surfaces))), alloc.unit_operating_point().gamma_rad)
        np.testing.assert_allclose(alloc.effectiveness_matrix(op), b1 * np.array(alloc.column_scales(op)),
                                   rtol=1e-12, atol=0)


def test_normalisation_mapping(alloc):
    af = alloc.airframe
    res = alloc.allocate(af.mass_kg * 9.81, (0.0, 0.0, 0.0), ZERO, 0.005)
    for name, u, n, unit in zip(res.names, res.signals, res.normalized, res.units):
        if unit == "RPM":  # linear in speed: idle -> 0, max -> 1
            p = af.propeller
            assert n == pytest.approx((u - p.idle_rpm) / (p.max_rpm - p.idle_rpm))
        elif unit == "deg":
            s = next(s for s in af.surfaces if s.name == name)
            assert n == pytest.approx(u / s.max_deflection_deg)
        else:
            assert unit == "Hz" and n == pytest.approx(u / af.flapper.max_hz)


def test_result_in_output_order_with_units(alloc):
    af = alloc.airframe
    res = alloc.allocate(af.mass_kg * 9.81, ZERO, ZERO, 0.005)
    assert isinstance(res, AllocationResult)
    assert res.names == af.outputs
    assert len(res.signals) == len(res.units) == len(res.normalized) == len(res.saturated_flags) == len(af.outputs)
    rotor_names = {r.name for r in af.rotors}
    for name, unit in zip(res.names, res.units):
        assert unit == ("RPM" if name in rotor_names else "Hz" if af.flapper and name == af.flapper.name else "deg")
    assert alloc.effectiveness_matrix().shape == (4, len(af.outputs))
    with pytest.raises(Exception):
        res.saturated = True  # frozen


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_raises_typed_error(alloc, bad):
    f = alloc.airframe.mass_kg * 9.81
    cases = [(bad, ZERO, ZERO, 0.005), (f, (0.0, bad, 0.0), ZERO, 0.005), (f, ZERO, (bad, 0.0, 0.0), 0.005),
             (f, ZERO, ZERO, bad)]
    for args in cases:
        with pytest.raises(NonFiniteInputError):
            alloc.allocate(*args)
    res = alloc.allocate(f, ZERO, ZERO, 0.005)  # still healthy afterwards
    assert all(math.isfinite(u) for u in res.signals)


def test_non_positive_dt_rejected(alloc):
    with pytest.raises(ValueError):
        alloc.allocate(1.0, ZERO, ZERO, 0.0)


def test_reset_makes_runs_repeatable(alloc):
    f = alloc.airframe.mass_kg * 9.81
    seq = modest_wrenches(alloc, 10, seed=3)
    first = [alloc.allocate(fi, m, (1.0, 0.0, 0.0), 0.01).signals for fi, m in seq]
    alloc.reset()
    again = [alloc.allocate(fi, m, (1.0, 0.0, 0.0), 0.01).signals for fi, m in seq]
    assert first == again
    assert alloc.allocate(f, ZERO, ZERO, 0.01).signals


def test_saturation_reports_commanded_and_achieved(alloc):
    af = alloc.airframe
    res = alloc.allocate(3.0 * af.fc_max_n, ZERO, ZERO, 0.005)
    assert res.saturated and any(res.saturated_flags)
    assert res.commanded_force == 3.0 * af.fc_max_n
    assert res.achieved_force <= af.fc_max_n * (1 + 1e-9)
