"""Agile fixed-wing (McFoamy), Eq. (67)–(69), and the thrust raise of Sect. 4.2.2."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unicontrol_offboard.airframe import RHO_SEA_LEVEL_KG_M3
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.allocation.actuators import advance_ratio, slipstream_speed
from unicontrol_offboard.allocation.base import OperatingPoint

from .conftest import airframe, weight

ZERO = (0.0, 0.0, 0.0)


@pytest.fixture
def fw():
    return make_allocator(airframe("agile_fixed_wing"))


def column(alloc, name):
    return alloc.effectiveness_matrix()[:, alloc.names.index(name)]


def test_surface_moment_signs_follow_table1(fw):
    """Positive aileron → negative roll (the paper: negative aileron induces positive roll); positive
    elevator (d̂_3 = −z at the tail) → nose-down (negative pitch); positive rudder (d̂_4 = +y at the
    tail) → negative yaw. Each surface acts on its own axis only; the throttle only on the force."""
    ail, elev, rud, thr = (column(fw, n) for n in ("aileron", "elevator", "rudder", "throttle"))
    assert ail[1] < 0 and ail[0] == ail[2] == ail[3] == 0
    assert elev[2] < 0 and elev[0] == elev[1] == elev[3] == 0
    assert rud[3] < 0 and rud[0] == rud[1] == rud[2] == 0
    assert thr[0] > 0 and np.all(thr[1:] == 0)


def test_effectiveness_by_hand_at_hover_slipstream(fw):
    af = fw.airframe
    v2 = 2 * weight(af) / (RHO_SEA_LEVEL_KG_M3 * af.propeller.disk_area_m2)  # Eq. 61 hover floor, squared
    b = fw.effectiveness_matrix(fw.hover_operating_point())
    assert b[1, 1] == pytest.approx(-1.0665e-4 * v2 * 2 * 0.24)
    assert b[2, 2] == pytest.approx(-4.0034e-4 * v2 * 0.54)
    assert b[3, 3] == pytest.approx(-4.4899e-4 * v2 * 0.60)
    assert b[0, 0] == pytest.approx(2.245e-7)


def test_fast_inverse_equals_numeric_inverse(fw):
    rng = np.random.default_rng(0)
    for _ in range(20):
        op = OperatingPoint((float(rng.uniform(0, 0.5)),), (float(rng.uniform(5, 30)),) * 3)
        np.testing.assert_allclose(np.array(fw.inverse_rows(op)), np.linalg.inv(fw.effectiveness_matrix(op)),
                                   rtol=1e-12)


def test_thrust_raised_when_a_surface_saturates(fw):
    af = fw.airframe
    f = 0.5 * weight(af)
    m = (0.3, 0.0, 0.0)  # > 0.22 N·m, the aileron's authority at the hover slipstream
    res = fw.allocate(f, m, ZERO, 0.005)
    assert res.saturated and res.saturated_flags[res.names.index("aileron")]
    assert res.signals[res.names.index("aileron")] == pytest.approx(-30.0)
    assert res.achieved_force > f  # thrust raised for slipstream; both reported
    assert res.commanded_force == f
    # the raise is exactly the thrust whose steady slipstream puts the aileron at its limit
    b1 = fw.effectiveness_matrix(OperatingPoint((0.0,), (1.0, 1.0, 1.0)))
    v2_req = 0.3 / abs(b1[1, 1]) / 30.0
    t_req = 0.5 * RHO_SEA_LEVEL_KG_M3 * af.propeller.disk_area_m2 * v2_req
    assert res.achieved_force == pytest.approx(t_req, rel=1e-9)


def test_raised_thrust_recovers_the_moment_once_the_slipstream_settles(fw):
    af = fw.airframe
    f, m = 0.5 * weight(af), (0.3, 0.0, 0.0)
    moments = [fw.allocate(f, m, ZERO, 0.005).achieved_moment[0] for _ in range(400)]  # 2 s
    assert moments[0] < 0.9 * 0.3 and moments[-1] == pytest.approx(0.3, rel=1e-6)
    res = fw.steady_state(f, m)
    assert res.achieved_moment[0] == pytest.approx(0.3, rel=1e-9)
    assert res.signals[res.names.index("aileron")] == pytest.approx(-30.0, rel=1e-9)
    assert res.achieved_force > f


def test_thrust_saturates_too_when_full_slipstream_is_not_enough(fw):
    af = fw.airframe
    res = fw.steady_state(0.5 * weight(af), (0.0, 10.0, 0.0))  # pitch beyond any slipstream (3.5 N·m at full thrust)
    assert res.normalized[res.names.index("throttle")] == pytest.approx(1.0)
    assert res.saturated_flags[res.names.index("throttle")] and res.saturated_flags[res.names.index("elevator")]
    assert res.signals[res.names.index("elevator")] == pytest.approx(-50.0)
    assert 3.0 < res.achieved_moment[1] < 10.0


def test_no_raise_without_saturation_and_option_off(fw):
    af = fw.airframe
    f = 0.5 * weight(af)
    res = fw.steady_state(f, (0.01, -0.02, 0.01))
    assert res.achieved_force == pytest.approx(f) and not res.saturated
    plain = make_allocator(af, raise_thrust=False)
    res = plain.allocate(f, (0.3, 0.0, 0.0), ZERO, 0.005)
    assert res.achieved_force == pytest.approx(f) and res.saturated


def test_slipstream_includes_forward_speed(fw):
    af = fw.airframe
    v_b = (12.0, 0.0, 1.0)  # v_bl is the component along f̂_b = x
    fw.steady_state(2.0, ZERO, v_b)
    assert fw.operating_point.v_s[0] == pytest.approx(slipstream_speed(12.0, 2.0, af.propeller.disk_area_m2))
    assert fw.operating_point.j[0] == pytest.approx(
        min(0.5, math.hypot(12.0, 1.0) / (2 * af.propeller.radius_m * fw.allocate(2.0, ZERO, v_b, 2.0).signals[0] / 60)),
        rel=1e-6)


def test_idle_throttle_clip_equals_generic_desaturation(fw):
    """The direct clip of the decoupled throttle (fast path) is what sequential desaturation gives."""
    from unicontrol_offboard.allocation.desaturation import sequential_desaturation

    rng = np.random.default_rng(8)
    for _ in range(20):
        f = float(rng.uniform(-1.0, 0.2))  # below idle thrust
        m = tuple(float(v) for v in rng.uniform(-0.05, 0.05, 3))
        res = fw.allocate(f, m, (6.0, 0.0, 0.0), 0.01)
        op = fw.operating_point
        ref, limited = sequential_desaturation(fw.inverse_rows(op), (f, *m), fw.lo, fw.hi, fw.axis_priority)
        assert limited
        np.testing.assert_allclose(res.variables, ref, rtol=1e-12)
        assert res.saturated_flags[0] and res.normalized[0] == 0.0
        np.testing.assert_allclose(res.achieved_moment, m, rtol=1e-9)


# ---------------------------------------------------------------- issue 15 §1.1: raise only for a saturated surface
def test_no_thrust_raise_while_every_surface_fits_at_the_slipstream_floor(fw):
    """0.4 N and 1.0 N·m of pitch in hover: the slipstream is at its hover floor (Sect. 4.1.2), where the
    elevator needs −32.5° of its ±50°. No surface saturates, so the thrust is not raised (Sect. 4.2.2):
    0.4 N is below the idle thrust, so the throttle sits at idle (0.66 N), not at the 2.87 N of a raise."""
    res = fw.steady_state(0.4, (0.0, 1.0, 0.0))
    p = fw.airframe.propeller
    assert res.saturated_flags == (True, False, False, False)
    assert res.signals[0] == pytest.approx(p.idle_rpm, rel=1e-12)
    assert res.achieved_force == pytest.approx(thrust_at_own_advance_ratio(fw, p.idle_rpm, 0.0), rel=1e-9)
    np.testing.assert_allclose(res.achieved_moment, (0.0, 1.0, 0.0), rtol=1e-9, atol=1e-12)
    assert res.signals[res.names.index("elevator")] == pytest.approx(-32.53, abs=0.01)
    above_idle = fw.steady_state(1.0, (0.0, 1.0, 0.0))
    assert above_idle.achieved_force == pytest.approx(1.0, rel=1e-9) and not above_idle.saturated


def test_raise_starts_where_the_floor_slipstream_no_longer_suffices(fw):
    """Just inside the elevator's reach at the floor: no raise; just beyond: the thrust whose steady
    slipstream puts the elevator exactly at its limit."""
    floor_auth = 50.0 * abs(fw.effectiveness_matrix(fw.hover_operating_point())[2, 2])
    inside = fw.steady_state(1.0, (0.0, 0.999 * floor_auth, 0.0))
    assert inside.achieved_force == pytest.approx(1.0, rel=1e-9) and not inside.saturated
    beyond = fw.steady_state(1.0, (0.0, 1.01 * floor_auth, 0.0))
    assert beyond.achieved_force > weight(fw.airframe)
    assert beyond.signals[beyond.names.index("elevator")] == pytest.approx(-50.0, rel=1e-9)
    assert beyond.achieved_moment[1] == pytest.approx(1.01 * floor_auth, rel=1e-9)


# ------------------------------------------------------ issue 15 §1.2: advance ratio consistent with the speed
def thrust_at_own_advance_ratio(fw, rpm, speed):
    p = fw.airframe.propeller
    return p.k_t(advance_ratio(speed, rpm, p.radius_m, p.j_max)) * rpm * rpm


def test_throttle_settles_at_high_advance_ratio_in_the_200hz_loop(fw):
    """1.708 N at 9.58 m/s (J ≈ 0.49, where Eq. 59 with the previous step's speed is unstable): the
    propeller speed settles and its thrust at its own advance ratio equals the command."""
    v_b = (9.58, 0.0, 0.0)
    rpm = [fw.allocate(1.708, ZERO, v_b, 0.005).signals[0] for _ in range(400)]
    tail = rpm[-50:]
    assert max(tail) - min(tail) <= 1e-9 * tail[-1]
    assert thrust_at_own_advance_ratio(fw, rpm[-1], 9.58) == pytest.approx(1.708, rel=1e-9)
    p = fw.airframe.propeller
    assert fw.operating_point.j[0] == pytest.approx(advance_ratio(9.58, rpm[-1], p.radius_m, p.j_max), rel=1e-9)


@pytest.mark.parametrize("steps", [20, 21])
def test_steady_state_does_not_depend_on_when_it_stops(fw, steps):
    res = fw.steady_state(1.708, ZERO, (9.58, 0.0, 0.0), max_steps=steps)
    assert thrust_at_own_advance_ratio(fw, res.signals[0], 9.58) == pytest.approx(1.708, rel=1e-9)
    assert res.achieved_force == pytest.approx(1.708, rel=1e-9)
