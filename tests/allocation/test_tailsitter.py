"""Tailsitter, Eq. (70)–(72): two propellers, two elevons, each washed by its own propeller."""

from __future__ import annotations

import numpy as np
import pytest

from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.base import OperatingPoint

from .conftest import airframe, weight

ZERO = (0.0, 0.0, 0.0)


@pytest.fixture
def ts():
    return make_allocator(airframe("tailsitter"))


def test_effectiveness_signs_from_table1(ts):
    b = ts.effectiveness_matrix()
    m1, m2, el, er = (b[:, ts.names.index(n)] for n in ("motor1", "motor2", "elevon_left", "elevon_right"))
    kt, kq = 5.0e-8, 8.1e-10
    np.testing.assert_allclose(m1, [kt, kq, 0.0, 0.15 * kt])  # +k_q f̂_b roll; r_1 = (0.05, -0.15, 0) yaw
    np.testing.assert_allclose(m2, [kt, -kq, 0.0, -0.15 * kt])
    # d̂_3 = +z at r_3 = (-0.15, -0.13, 0): negative roll, positive pitch; d̂_4 = -z mirrored
    assert el[0] == 0 and el[1] < 0 and el[2] > 0 and el[3] == 0
    assert er[0] == 0 and er[1] < 0 and er[2] < 0 and er[3] == 0
    assert el[1] == pytest.approx(er[1]) and el[2] == pytest.approx(-er[2])


def test_each_elevon_uses_its_own_propeller_slipstream(ts):
    f = weight(ts.airframe)
    ts.steady_state(f, (0.0, 0.0, 0.2))  # yaw: differential thrust, motor1 faster
    v_left, v_right = ts.operating_point.v_s
    assert v_left > v_right
    res = ts.steady_state(f, ZERO)
    assert ts.operating_point.v_s[0] == pytest.approx(ts.operating_point.v_s[1])
    assert not res.saturated


def test_fast_inverse_equals_numeric_inverse(ts):
    rng = np.random.default_rng(2)
    for _ in range(20):
        op = OperatingPoint(tuple(rng.uniform(0, 0.5, 2)), tuple(rng.uniform(5, 40, 2)))
        np.testing.assert_allclose(np.array(ts.inverse_rows(op)), np.linalg.inv(ts.effectiveness_matrix(op)),
                                   rtol=1e-10)


def test_pitch_from_elevons_opposite_deflection(ts):
    res = ts.steady_state(weight(ts.airframe), (0.0, 0.05, 0.0))
    el, er = res.signals[2], res.signals[3]
    assert el > 0 > er and el == pytest.approx(-er)
    assert res.signals[0] == pytest.approx(res.signals[1])


# --------------------------------------------- issue 15 §1.3: the exact solution when one exists within limits
# Force and yaw set the two thrusts (Eq. 71-72); yaw makes motor 1 faster, so the left elevon (washed by
# motor 1) gets the stronger slipstream. At equal slipstreams the left elevon would need more than 30°.
SPLIT_F, SPLIT_M, SPLIT_V = 7.5704, (-0.3754, 0.2132, 0.6909), (10.4348, 0.0, 0.0)
SPLIT_SIGNALS = (11035.0, 5445.0, 24.0, 19.8)  # RPM, RPM, deg, deg (rounded)


def assert_exact_split(res):
    assert not res.saturated
    assert res.achieved_force == pytest.approx(SPLIT_F, rel=1e-9)
    np.testing.assert_allclose(res.achieved_moment, SPLIT_M, rtol=1e-9)
    np.testing.assert_allclose(res.signals, SPLIT_SIGNALS, rtol=2e-3)


def test_steady_state_finds_the_in_limit_solution_that_needs_a_slipstream_split(ts):
    assert_exact_split(ts.steady_state(SPLIT_F, SPLIT_M, SPLIT_V))


def test_200hz_loop_reaches_it_after_a_step_in_the_moment(ts):
    for _ in range(200):
        ts.allocate(SPLIT_F, ZERO, SPLIT_V, 0.005)
    for _ in range(400):  # 2 s: the 2 Hz slipstream filter has settled
        res = ts.allocate(SPLIT_F, SPLIT_M, SPLIT_V, 0.005)
    assert_exact_split(res)
