"""Flapping-wing, Eq. (73)–(76): flapping frequency from g⁻¹, surfaces in the flapping wing's wake."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.actuators import slipstream_speed

from .conftest import airframe, weight

ZERO = (0.0, 0.0, 0.0)


@pytest.fixture
def fwm():
    return make_allocator(airframe("flapping_wing"))


def test_frequency_is_g_inverse_of_force(fwm):
    fl = fwm.airframe.flapper
    for f in np.linspace(0.0, 0.9 * fl.g(fl.max_hz), 7):
        res = fwm.allocate(float(f), ZERO, ZERO, 0.01)
        u = res.signals[res.names.index("flapper")]
        assert u == pytest.approx(fl.g_inv(f), abs=1e-12)  # Eq. (76)
        assert fl.g(u) == pytest.approx(f, abs=1e-12)
        assert res.units[res.names.index("flapper")] == "Hz"
        assert res.normalized[res.names.index("flapper")] == pytest.approx(u / fl.max_hz)


def test_frequency_limited_to_max(fwm):
    fl = fwm.airframe.flapper
    res = fwm.allocate(10 * fl.g(fl.max_hz), ZERO, ZERO, 0.01)
    assert res.signals[0] == pytest.approx(fl.max_hz) and res.saturated_flags[0]


def test_slipstream_from_flapping_thrust_and_stroke_disk(fwm):
    af = fwm.airframe
    fl = af.flapper
    f = 1.2 * weight(af)
    fwm.steady_state(f, ZERO, (1.0, 0.0, 0.0))
    assert fwm.operating_point.v_s == pytest.approx((slipstream_speed(1.0, f, math.pi * fl.stroke_radius_m ** 2),) * 3)


def test_surface_signs_as_fixed_wing(fwm):
    b = fwm.effectiveness_matrix()
    assert b[1, 1] < 0 and b[2, 2] < 0 and b[3, 3] < 0  # aileron, elevator, rudder (Table 1 d̂'s)
    assert b[0, 0] == 1.0 and np.all(b[1:, 0] == 0)  # flapper through the CG: force only
