"""Attitude controller, Eq. (12)–(14), in closed loop with a rigid body (Eqs. 2–4), and Eq. (25)."""

import math

import numpy as np
import pytest

from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.control import Reference, State, UnifiedController
from unicontrol_offboard.control.attitude import attitude_error

from .rigid_body import RigidBody

rng = np.random.default_rng(7)


def lyapunov_v(q, q_ref, w, k_ap):
    """Eq. (25) with K_ap = k·1 and the sign flip: V = ½ ωᵀ K_ap⁻¹ ω + 2 acos(Δq0)²."""
    d = fr.qmul(fr.qconj(q), q_ref)
    d0 = min(1.0, abs(d[0]))
    return 0.5 * float(np.dot(w, w)) / k_ap + 2.0 * math.acos(d0) ** 2


def test_error_sign_flip_keeps_error_below_180():
    q_ref = fr.IDENTITY_Q
    for angle in (0.5, 2.0, 3.0, math.radians(179.0), math.radians(181.0), math.radians(270.0)):
        q = fr.q_from_axis_angle((0.0, 1.0, 0.0), angle)
        e = attitude_error(q, q_ref)
        expected = -fr.wrap_pi(angle)  # rotate back the short way
        assert np.linalg.norm(e) <= math.pi + 1e-12
        assert e[1] == pytest.approx(expected, abs=1e-9)
    # q and -q are the same attitude: same error
    q = fr.q_from_axis_angle((1.0, 2.0, 3.0), 2.5)
    assert np.allclose(attitude_error(q, q_ref), attitude_error(tuple(-x for x in q), q_ref))


def test_eq13_precise_near_zero_error():
    for tiny in (1e-4, 1e-8, 1e-12, 1e-15):
        q = fr.q_from_axis_angle((0.0, 0.0, 1.0), tiny)
        e = attitude_error(q, fr.IDENTITY_Q)
        assert e[2] == pytest.approx(-tiny, rel=1e-9)
    assert attitude_error(fr.IDENTITY_Q, fr.IDENTITY_Q) == (0.0, 0.0, 0.0)


def closed_loop(q0, w0, q_ref, airframe="quadrotor", t_end=2.5, dt=2e-3):
    af = load_airframe(airframe)
    ctl = UnifiedController(af)
    body = RigidBody(af.mass_kg, af.inertia_kg_m2, af.force_axis_b, gravity=False)
    k_ap = af.gains.K_ap[0][0]
    x = np.zeros(13)
    x[6:10], x[10:13] = q0, w0
    ref = Reference(q=q_ref, position_control=False)
    vs, errs = [], []
    for _ in range(int(t_end / dt)):
        st = State(p_i=tuple(x[0:3]), v_b=tuple(x[3:6]), q=tuple(x[6:10]), omega_b=tuple(x[10:13]))
        out = ctl.update(st, ref, dt)
        vs.append(lyapunov_v(x[6:10], q_ref, x[10:13], k_ap))
        errs.append(fr.rotation_angle(fr.qmul(fr.qconj(tuple(x[6:10])), q_ref)))
        x = body.step(x, 0.0, out.m_c, dt)
    return np.array(vs), np.array(errs)


@pytest.mark.parametrize("airframe", ["quadrotor", "agile_fixed_wing"])
def test_random_attitudes_converge_and_lyapunov_never_increases(airframe):
    cases = []
    for _ in range(6):
        cases.append((fr.qnormalize(tuple(rng.normal(size=4))), tuple(rng.normal(scale=3.0, size=3))))
    # the antipode (q = -q_ref, the same attitude: no error) and 179° / 180° errors
    q_ref = fr.q_from_euler(0.2, -0.3, 1.0)
    cases.append((tuple(-x for x in q_ref), (0.0, 0.0, 0.0)))
    for axis in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)):
        cases.append((fr.qmul(q_ref, fr.q_from_axis_angle(axis, math.radians(179.0))), (0.0, 0.0, 0.0)))
    cases.append((fr.qmul(q_ref, fr.q_from_axis_angle((0, 1, 0), math.radians(180.0))), (0.1, 0.0, 0.0)))
    for q0, w0 in cases:
        vs, errs = closed_loop(q0, w0, q_ref, airframe)
        dv = np.diff(vs)
        # V of Eq. (25) is non-increasing (Eq. 30), up to the RK4 integration error
        assert dv.max() <= 1e-6 * max(1.0, vs[0]), (q0, w0, dv.max())
        assert errs[-1] < math.radians(0.5), (q0, w0, math.degrees(errs[-1]))
        assert vs[-1] < 1e-3 * max(vs[0], 1e-3)


def test_antipode_is_not_unwound():
    """q = −q_ref is zero error: the controller must not rotate the body a full turn."""
    q_ref = fr.q_from_euler(0.0, 0.0, 0.5)
    vs, errs = closed_loop(tuple(-x for x in q_ref), (0.0, 0.0, 0.0), q_ref, t_end=0.5)
    assert errs.max() < 1e-9


def test_rate_feedforward_tracks_a_rolling_reference():
    """ω_ref enters Eq. (14) through C_bi C_ri^T: a 2 rad/s roll reference is tracked with small lag."""
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af)
    body = RigidBody(af.mass_kg, af.inertia_kg_m2, af.force_axis_b, gravity=False)
    x = np.zeros(13)
    x[6] = 1.0
    dt, rate = 1e-3, 2.0
    for k in range(3000):
        t = k * dt
        q_ref = fr.q_from_euler(fr.wrap_pi(rate * t), 0.0, 0.0)
        ref = Reference(q=q_ref, omega_r=(rate, 0.0, 0.0), position_control=False)
        st = State(q=tuple(x[6:10]), omega_b=tuple(x[10:13]))
        out = ctl.update(st, ref, dt)
        x = body.step(x, 0.0, out.m_c, dt)
    q_ref = fr.q_from_euler(fr.wrap_pi(rate * 3000 * dt), 0.0, 0.0)
    assert fr.rotation_angle(fr.qmul(fr.qconj(tuple(x[6:10])), q_ref)) < math.radians(1.0)
    assert x[10] == pytest.approx(rate, rel=1e-3)


def test_gyroscopic_term_mu():
    af = load_airframe("agile_fixed_wing")
    ctl = UnifiedController(af)
    st = State(omega_b=(3.0, -2.0, 1.0))
    ref = Reference(position_control=False)
    m1 = np.array(ctl.update(st, ref, 0.005).m_c)
    ctl.set_gains(mu=0.0)
    m0 = np.array(ctl.update(st, ref, 0.005).m_c)
    inertia = np.array(af.inertia_kg_m2)
    w = np.array(st.omega_b)
    assert np.allclose(m1 - m0, np.cross(w, inertia @ w))
    assert np.linalg.norm(m1 - m0) > 0.0


def test_diagonal_fast_path_equals_general_law():
    """Eq. (14): the elementwise path used for diagonal I, K_ap, K_ad equals the matrix form."""
    from unicontrol_offboard.control.attitude import control_moment, control_moment_diagonal

    c_bi = fr.dcm_bi(fr.q_from_euler(0.3, -0.2, 1.0))
    c_ri = fr.dcm_bi(fr.q_from_euler(0.1, 0.4, -0.5))
    inertia = ((0.004, 0, 0), (0, 0.016, 0), (0, 0, 0.019))
    kp, kd = ((110, 0, 0), (0, 110, 0), (0, 0, 22)), ((20, 0, 0), (0, 20, 0), (0, 0, 4))
    args = (1.0, (0.1, -0.2, 0.3), c_bi, c_ri, (1.0, -2.0, 3.0), (0.5, 0.0, -0.2))
    full = control_moment(inertia, kp, kd, *args)
    fast = control_moment_diagonal((0.004, 0.016, 0.019), (110, 110, 22), (20, 20, 4), *args)
    assert np.allclose(full, fast, rtol=1e-12, atol=1e-15)
