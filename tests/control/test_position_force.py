"""Position (Eq. 6–8) and force (Eq. 9–11) controllers: signs, clamps and closed-loop convergence."""

import math

import numpy as np
import pytest

from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.control import NonFiniteInputError, Reference, State, UnifiedController
from unicontrol_offboard.control.position import augment_reference, theta_triad

from .rigid_body import RigidBody

HOVER_FW = fr.q_from_euler(0.0, math.pi / 2, 0.0)


def fly(airframe, q_ref, p0, t_end=12.0, dt=0.005, v0=(0, 0, 0)):
    af = load_airframe(airframe)
    ctl = UnifiedController(af)
    body = RigidBody(af.mass_kg, af.inertia_kg_m2, af.force_axis_b)
    x = np.zeros(13)
    x[0:3], x[3:6], x[6:10] = p0, v0, q_ref
    ref = Reference(p_i=(0.0, 0.0, -10.0), q=q_ref)
    hist = []
    for _ in range(int(t_end / dt)):
        st = State(p_i=tuple(x[0:3]), v_b=tuple(x[3:6]), q=tuple(x[6:10]), omega_b=tuple(x[10:13]))
        out = ctl.update(st, ref, dt)
        assert 0.0 <= out.f_c <= af.fc_max_n
        hist.append((x.copy(), out))
        for _ in range(5):  # physics at 1 kHz, control at 200 Hz
            x = body.step(x, out.f_c, out.m_c, dt / 5)
    return af, np.array([h[0] for h in hist]), [h[1] for h in hist]


@pytest.mark.parametrize("airframe,q_ref", [("quadrotor", fr.IDENTITY_Q), ("agile_fixed_wing", HOVER_FW)])
def test_hover_position_converges(airframe, q_ref):
    af, xs, outs = fly(airframe, q_ref, p0=(2.0, -1.5, -8.5))
    err = np.linalg.norm(xs[:, 0:3] - np.array([0.0, 0.0, -10.0]), axis=1)
    assert err[0] > 2.5
    assert err[-1] < 0.05, err[-1]
    # the final attitude is the reference attitude (no steady Θ left)
    q_end = tuple(xs[-1, 6:10])
    assert fr.rotation_angle(fr.qmul(fr.qconj(q_end), q_ref)) < math.radians(0.5)
    # hover force ≈ weight at the end
    assert outs[-1].f_c == pytest.approx(af.weight_n, rel=0.02)


def test_theta_sign_tilts_thrust_toward_the_target():
    """Quadrotor, target 1 m north: Θ_y < 0 (nose down), so the augmented thrust points north."""
    f_hat = (0.0, 0.0, -1.0)
    c = fr.dcm_bi(fr.IDENTITY_Q)
    th = theta_triad(f_hat, c, c, (0, 0, 0), (0, 0, 0), (1.0, 0.0, 0.0), (0, 0, 0), 0.08, 0.1, math.radians(45))
    assert th[1] < 0.0 and th[0] == 0.0 and th[2] == 0.0
    q_aug = augment_reference(fr.IDENTITY_Q, th)
    thrust_i = fr.to_inertial(q_aug, f_hat)
    assert thrust_i[0] > 0.0  # north component
    # target 1 m east: roll right (Θ_x > 0), thrust east
    th = theta_triad(f_hat, c, c, (0, 0, 0), (0, 0, 0), (0.0, 1.0, 0.0), (0, 0, 0), 0.08, 0.1, math.radians(45))
    assert th[0] > 0.0
    assert fr.to_inertial(augment_reference(fr.IDENTITY_Q, th), f_hat)[1] > 0.0


def test_theta_clamped_at_45_deg():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af)
    out = ctl.update(State(p_i=(500.0, -800.0, 0.0)), Reference(p_i=(0.0, 0.0, 0.0)), 0.005)
    assert max(abs(t) for t in out.theta) == pytest.approx(math.radians(45.0))
    assert abs(out.theta[0]) == pytest.approx(math.radians(45.0))
    assert abs(out.theta[1]) == pytest.approx(math.radians(45.0))


def test_augmentation_order_is_z_then_y_then_x():
    th = (0.3, -0.2, 0.4)
    q_ref = fr.q_from_euler(0.1, 0.2, 0.3)
    expected = fr.qmul(fr.qmul(fr.qmul(q_ref, fr.qaxis(2, th[2])), fr.qaxis(1, th[1])), fr.qaxis(0, th[0]))
    assert np.allclose(augment_reference(q_ref, th), expected, atol=1e-15)


def test_position_controller_switch():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af)
    st = State(p_i=(3.0, 2.0, -1.0))
    out = ctl.update(st, Reference(position_control=False), 0.005)
    assert out.theta == (0.0, 0.0, 0.0) and out.q_ref_aug == fr.IDENTITY_Q
    out = ctl.update(st, Reference(position_control=True), 0.005)
    assert out.theta != (0.0, 0.0, 0.0)


def test_force_is_projection_and_limited():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af)
    # level hover: f_c = m g
    assert ctl.update(State(), Reference(), 0.005).f_c == pytest.approx(af.weight_n)
    # tilted by 60° about x with no augmentation: the projection of m g on the thrust axis is m g cos 60°
    q = fr.q_from_euler(math.radians(60), 0.0, 0.0)
    out = UnifiedController(af).update(State(q=q), Reference(q=q, position_control=False), 0.005)
    assert out.f_c == pytest.approx(af.weight_n * 0.5)
    # upside down: never negative
    q = fr.q_from_euler(math.pi, 0.0, 0.0)
    assert UnifiedController(af).update(State(q=q), Reference(q=q), 0.005).f_c == 0.0
    # huge climb demand: limited to f_c,max
    out = UnifiedController(af).update(State(p_i=(0.0, 0.0, 100.0)), Reference(), 0.005)
    assert out.f_c == pytest.approx(af.fc_max_n) and out.f_c_unclamped > af.fc_max_n


def test_height_integral_is_bounded_and_frozen_when_saturated():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af)
    lim = af.gains.height_integral_limit_m_s
    for _ in range(2000):  # 10 s, 0.5 m below the reference: integral would reach 5 m·s
        ctl.update(State(p_i=(0.0, 0.0, 0.5)), Reference(), 0.005)
    assert ctl.force.height_integral_m_s == pytest.approx(-lim)  # Δh = p_z^ref − p_z < 0 (NED)
    ctl2 = UnifiedController(af)
    for _ in range(200):  # 100 m below: f_c saturated at max → no integration at all
        ctl2.update(State(p_i=(0.0, 0.0, 100.0)), Reference(), 0.005)
    assert ctl2.force.height_integral_m_s == 0.0


def test_fixed_wing_level_flight_force_cancels_drag():
    """Level flight at 9 m/s with the reference speed: f_c equals the model drag along x (Eq. 11)."""
    af = load_airframe("agile_fixed_wing")
    ctl = UnifiedController(af)
    alpha = math.radians(10.0)
    q = fr.q_from_euler(0.0, alpha, 0.0)
    v_b = fr.to_body(q, (9.0, 0.0, 0.0))
    out = ctl.update(State(q=q, v_b=v_b), Reference(q=q, v_r=v_b, position_control=False), 0.005)
    f_aero = ctl.force.aero(v_b)
    gravity_x = -af.mass_kg * fr.to_body(q, (0, 0, fr.GRAVITY_M_S2))[0]
    assert f_aero[0] < 0.0  # drag
    assert out.f_c == pytest.approx(-f_aero[0] + gravity_x, rel=1e-9)


def test_gains_change_between_steps():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af)
    st = State(q=fr.q_from_euler(0.1, 0.0, 0.1))
    ref = Reference(position_control=False)
    m1 = ctl.update(st, ref, 0.005).m_c
    ctl.set_gains(K_ap=[110.0, 110.0, 22.0], K_ad=[20.0, 20.0, 4.0])  # flip case 2, Sect. 5.3.2
    m2 = ctl.update(st, ref, 0.005).m_c
    assert m2[0] == pytest.approx(m1[0], rel=0.05)
    assert abs(m2[2]) < 0.3 * abs(m1[2])
    assert ctl.gains.K_ap[2][2] == 22.0 and ctl.gains.K_ad[1][1] == 20.0


@pytest.mark.parametrize("field,value", [("p_i", (math.nan, 0, 0)), ("v_b", (0, math.inf, 0)),
                                         ("q", (math.nan, 0, 0, 0)), ("omega_b", (0, 0, -math.inf))])
def test_nan_state_raises_typed_error(field, value):
    ctl = UnifiedController(load_airframe("quadrotor"))
    with pytest.raises(NonFiniteInputError, match=field):
        ctl.update(State(**{field: value}), Reference(), 0.005)


@pytest.mark.parametrize("field,value", [("p_i", (0, math.nan, 0)), ("q", (1, 0, math.inf, 0)),
                                         ("v_r", (math.nan,) * 3), ("omega_r", (0, 0, math.nan))])
def test_nan_reference_raises_typed_error(field, value):
    ctl = UnifiedController(load_airframe("agile_fixed_wing"))
    with pytest.raises(NonFiniteInputError, match=field):
        ctl.update(State(), Reference(**{field: value}), 0.005)


def test_bad_dt_and_zero_quaternion():
    ctl = UnifiedController(load_airframe("quadrotor"))
    for dt in (0.0, -0.01, math.nan):
        with pytest.raises(NonFiniteInputError):
            ctl.update(State(), Reference(), dt)
    with pytest.raises(NonFiniteInputError):
        ctl.update(State(q=(0.0, 0.0, 0.0, 0.0)), Reference(), 0.005)
