"""Quadrotor X, Eq. (64)–(66), Table 1 geometry and spin directions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.base import OperatingPoint
from unicontrol_offboard.allocation.quadrotor import effectiveness

from .conftest import airframe, hover_rpm, weight

ZERO = (0.0, 0.0, 0.0)


@pytest.fixture
def quad():
    return make_allocator(airframe("quadrotor"))


def by_name(res):
    return dict(zip(res.names, res.signals))


def test_hover_each_rotor_at_sqrt_mg_over_4kt(quad):
    af = quad.airframe
    res = quad.allocate(weight(af), ZERO, ZERO, 0.005)
    expected = math.sqrt(af.mass_kg * 9.80665 / (4 * 6.91e-8))
    assert expected == pytest.approx(hover_rpm(af))
    for u in res.signals:
        assert u == pytest.approx(expected, rel=1e-12)
    assert not res.saturated


def test_effectiveness_matches_table1_by_hand(quad):
    kt, kq, a = 6.91e-8, 1.12e-9, 0.1626
    b = quad.effectiveness_matrix()
    # columns motor1..4 at r = (a, a), (-a, -a), (a, -a), (-a, a); f_b = -z
    np.testing.assert_allclose(b[0], [kt] * 4)
    np.testing.assert_allclose(b[1], [-a * kt, a * kt, a * kt, -a * kt])  # roll = -y k_t
    np.testing.assert_allclose(b[2], [a * kt, -a * kt, a * kt, -a * kt])  # pitch = +x k_t
    np.testing.assert_allclose(b[3], [kq, kq, -kq, -kq])  # spin -1 -> +k_q about +z


def test_positive_roll_speeds_up_left_rotors(quad):
    af = quad.airframe
    hover = by_name(quad.allocate(weight(af), ZERO, ZERO, 0.005))
    rolled = by_name(quad.allocate(weight(af), (0.2, 0.0, 0.0), ZERO, 0.005))
    for r in af.rotors:
        if r.position_m[1] < 0:  # left (-y)
            assert rolled[r.name] > hover[r.name]
        else:
            assert rolled[r.name] < hover[r.name]


def test_positive_pitch_speeds_up_front_rotors(quad):
    af = quad.airframe
    hover = by_name(quad.allocate(weight(af), ZERO, ZERO, 0.005))
    pitched = by_name(quad.allocate(weight(af), (0.0, 0.2, 0.0), ZERO, 0.005))
    for r in af.rotors:
        assert (pitched[r.name] > hover[r.name]) == (r.position_m[0] > 0)


def test_positive_yaw_speeds_up_rotors_with_plus_z_reaction_torque(quad):
    af = quad.airframe
    hover = by_name(quad.allocate(weight(af), ZERO, ZERO, 0.005))
    yawed = by_name(quad.allocate(weight(af), (0.0, 0.0, 0.05), ZERO, 0.005))
    plus_z = {r.name for r in af.rotors if r.spin * af.force_axis_b[2] > 0}  # spin·k_q·f̂_b has +z
    assert plus_z == {"motor1", "motor2"}
    for r in af.rotors:
        assert (yawed[r.name] > hover[r.name]) == (r.name in plus_z)


def test_constant_inverse_is_eq66_inverse(quad):
    b = quad.effectiveness_matrix()
    np.testing.assert_allclose(np.array(quad.inverse_rows(quad.hover_operating_point())), np.linalg.inv(b),
                               rtol=1e-12)
    # J does not enter Table 1's constant k_t, k_q
    op = OperatingPoint((0.4, 0.1, 0.0, 0.5), ())
    np.testing.assert_allclose(effectiveness(quad.geometry, quad.airframe.propeller, op), b, rtol=0)


def test_yaw_sacrificed_first_thrust_roll_pitch_kept(quad):
    af = quad.airframe
    f, m = weight(af), (0.3, -0.2, 5.0)  # 5 N·m yaw is far beyond k_q authority
    res = quad.allocate(f, m, ZERO, 0.005)
    assert res.saturated
    assert res.achieved_force == pytest.approx(f, rel=1e-9)
    assert res.achieved_moment[0] == pytest.approx(0.3, rel=1e-9)
    assert res.achieved_moment[1] == pytest.approx(-0.2, rel=1e-9)
    assert 0.0 <= res.achieved_moment[2] < 5.0  # as much yaw as fits, same sign
    assert res.achieved_moment[2] > 0.05
    assert any(res.saturated_flags)


@pytest.fixture
def quad_thrust_first():
    return make_allocator(airframe("quadrotor"), airmode=False)


def test_roll_pitch_scaled_together_keeping_thrust(quad_thrust_first):
    quad = quad_thrust_first
    af = quad.airframe
    f, m = weight(af), (3.0, 1.5, 0.0)  # beyond the roll/pitch authority at hover thrust
    res = quad.allocate(f, m, ZERO, 0.005)
    assert res.saturated
    assert res.achieved_force == pytest.approx(f, rel=1e-9)
    mx, my, _ = res.achieved_moment
    assert 0 < mx < 3.0 and my / mx == pytest.approx(0.5, rel=1e-9)  # direction kept


def test_thrust_limits_idle_and_max(quad_thrust_first):
    quad = quad_thrust_first
    af = quad.airframe
    lo = quad.allocate(0.0, ZERO, ZERO, 0.005)
    assert all(u == pytest.approx(af.propeller.idle_rpm) for u in lo.signals)
    assert lo.achieved_force == pytest.approx(4 * 6.91e-8 * af.propeller.idle_rpm ** 2)
    assert all(n == pytest.approx(0.0, abs=1e-12) for n in lo.normalized)
    hi = quad.allocate(10 * af.fc_max_n, (0.1, 0.0, 0.0), ZERO, 0.005)
    assert all(n == pytest.approx(1.0) for n in hi.normalized)
    assert hi.achieved_force == pytest.approx(af.fc_max_n) and all(hi.saturated_flags)


def test_max_speed_from_thrust_to_weight():
    af = airframe("quadrotor")
    assert 4 * af.propeller.k_t(0) * af.propeller.max_rpm ** 2 == pytest.approx(2.9 * weight(af))


def test_axis_priority_is_data():
    af = airframe("quadrotor")
    yaw_first = make_allocator(af, axis_priority=((0,), (3,), (1, 2)))
    f, m = weight(af), (3.0, 1.5, 0.1)  # roll/pitch beyond reach; 0.1 N·m yaw fits alone (max 0.12)
    res = yaw_first.allocate(f, m, ZERO, 0.005)
    assert res.achieved_force == pytest.approx(f, rel=1e-9)
    assert res.achieved_moment[2] == pytest.approx(0.1, rel=1e-9)
    assert res.achieved_moment[0] < 3.0
    default = make_allocator(af).allocate(f, m, ZERO, 0.005)
    assert default.achieved_moment[0] > res.achieved_moment[0]
    for bad in (((1,), (0,), (2, 3)), ((0,), (1, 2)), ((0,), (1, 1), (2, 3))):
        with pytest.raises(ValueError):
            make_allocator(af, axis_priority=bad)


def test_airmode_lowers_thrust_at_the_top_to_keep_roll():
    """Default air mode: at full thrust a roll demand is met by lowering the collective (as PX4's mixer)."""
    af = airframe("quadrotor")
    quad = make_allocator(af)
    keep = make_allocator(af, airmode=False)
    m = (0.6, 0.0, 0.0)
    a, k = quad.allocate(af.fc_max_n, m, ZERO, 0.005), keep.allocate(af.fc_max_n, m, ZERO, 0.005)
    assert k.achieved_moment[0] == pytest.approx(0.0, abs=1e-9)  # thrust-first: no differential left
    assert a.achieved_moment[0] == pytest.approx(0.6, rel=1e-6)  # air mode: the roll moment is achieved
    # by the least thrust reduction: rotors 2, 3 (−y) stay at max, 1 and 4 drop by m_x / (2 · 0.1626 m)
    assert a.achieved_force == pytest.approx(af.fc_max_n - 0.6 / 0.1626, rel=1e-6)
    assert all(0.0 <= u <= 1.0 for u in a.normalized)


def test_airmode_raises_thrust_at_the_bottom_and_keeps_direction():
    af = airframe("quadrotor")
    quad = make_allocator(af)
    m = (0.4, -0.2, 0.0)
    res = quad.allocate(0.0, m, ZERO, 0.005)  # e.g. inverted in a flip: f_c = 0
    mx, my, _ = res.achieved_moment
    assert mx == pytest.approx(0.4, rel=1e-6) and my / mx == pytest.approx(-0.5, rel=1e-6)
    idle_force = 4 * af.propeller.k_t() * af.propeller.idle_rpm ** 2
    assert res.achieved_force > idle_force  # raised above the idle minimum
    # an impossible roll demand is scaled, never exceeding the limits, direction kept
    res = quad.allocate(0.0, (50.0, 25.0, 0.0), ZERO, 0.005)
    mx, my, _ = res.achieved_moment
    assert 0.0 < mx < 50.0 and my / mx == pytest.approx(0.5, rel=1e-6)
    assert all(0.0 <= u <= 1.0 for u in res.normalized)
