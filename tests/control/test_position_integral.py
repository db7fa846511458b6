"""The optional position integral (K_pi, control/position.py), an extension beyond the paper's PD law:
the PD law's steady offset under a constant force, its removal with K_pi, the clamp, the freeze, and that
K_pi = 0 is exactly the paper's law."""

import math

import numpy as np
import pytest

from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.control import Reference, State, UnifiedController
from unicontrol_offboard.control.position import theta_triad

from .rigid_body import RigidBody

G = fr.GRAVITY_M_S2


class PushedBody(RigidBody):
    """The test rigid body with a constant inertial force on it (a steady wind's drag, say)."""

    def __init__(self, *a, push_i=(0.0, 0.0, 0.0), **kw):
        super().__init__(*a, **kw)
        self.push_i = np.array(push_i, dtype=float)

    def deriv(self, x, f_c, m_c):
        d = super().deriv(x, f_c, m_c)
        R = fr.dcm_bi(tuple(x[6:10]))  # F_i -> F_b
        d[3:6] += np.array(R) @ self.push_i / self.m
        return d


def hover(k_pi, push_n=1.0, t_end=25.0, dt=0.005, limit=10.0):
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af, gains=af.gains.with_values(K_pp=0.12, K_pi=k_pi,
                                                           position_integral_limit_m_s=limit))
    body = PushedBody(af.mass_kg, af.inertia_kg_m2, af.force_axis_b, push_i=(push_n, 0.0, 0.0))
    x = np.zeros(13)
    x[2], x[6] = -10.0, 1.0
    ref = Reference(p_i=(0.0, 0.0, -10.0), q=fr.IDENTITY_Q)
    for _ in range(int(t_end / dt)):
        st = State(p_i=tuple(x[0:3]), v_b=tuple(x[3:6]), q=tuple(x[6:10]), omega_b=tuple(x[10:13]))
        out = ctl.update(st, ref, dt)
        x = body.step(x, out.f_c, out.m_c, dt)  # RK4 at the control step: smooth enough for this test
    return af, ctl, x


def test_pd_law_leaves_the_steady_offset_the_physics_predicts():
    af, _, x = hover(0.0, push_n=1.0)
    # at rest: the tilt Θ = K_pp e must carry the push, tan Θ = F / (m g)
    expected = math.atan(1.0 / (af.mass_kg * G)) / 0.12
    assert x[0] == pytest.approx(expected, rel=0.05)  # pushed north, it settles ~0.85 m north
    assert x[0] > 0.5


def test_integral_removes_the_offset():
    _, ctl, x = hover(0.03, push_n=1.0)
    assert abs(x[0]) < 0.02 and abs(x[1]) < 0.02
    # the integral holds the tilt instead: K_pi ∫e = -atan(F / m g) along north (it pulls back south)
    af = load_airframe("quadrotor")
    assert 0.03 * ctl.position_integral.integral_m_s[0] == pytest.approx(-math.atan(1.0 / (af.mass_kg * G)),
                                                                          rel=0.05)


def test_integral_is_clamped():
    _, ctl, _ = hover(0.03, push_n=4.0, t_end=6.0, limit=1.0)
    assert ctl.position_integral.integral_m_s[0] == pytest.approx(-1.0)  # wound up to -limit, no further


def test_integral_frozen_while_position_control_is_off_and_reset_clears_it():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af, gains=af.gains.with_values(K_pi=0.05))
    st = State(p_i=(1.0, 0.0, -10.0), q=fr.IDENTITY_Q)
    ctl.update(st, Reference(p_i=(0.0, 0.0, -10.0), q=fr.IDENTITY_Q, position_control=False), 0.01)
    assert ctl.position_integral.integral_m_s == [0.0, 0.0, 0.0]
    ctl.update(st, Reference(p_i=(0.0, 0.0, -10.0), q=fr.IDENTITY_Q), 0.01)
    assert ctl.position_integral.integral_m_s[0] == pytest.approx(-0.01)
    ctl.reset()
    assert ctl.position_integral.integral_m_s == [0.0, 0.0, 0.0]


def test_integral_frozen_while_theta_is_at_its_limit():
    af = load_airframe("quadrotor")
    ctl = UnifiedController(af, gains=af.gains.with_values(K_pi=0.05))
    out = ctl.update(State(p_i=(50.0, 0.0, -10.0), q=fr.IDENTITY_Q), Reference(p_i=(0.0, 0.0, -10.0),
                                                                              q=fr.IDENTITY_Q), 0.01)
    assert max(map(abs, out.theta)) == pytest.approx(math.radians(45.0))
    assert ctl.position_integral.integral_m_s == [0.0, 0.0, 0.0]


def test_k_pi_zero_is_the_papers_law():
    rng = np.random.default_rng(3)
    for _ in range(50):
        q, q_ref = fr.q_from_euler(*rng.uniform(-1, 1, 3)), fr.q_from_euler(*rng.uniform(-1, 1, 3))
        args = ((0.0, 0.0, 1.0), fr.dcm_bi(q), fr.dcm_bi(q_ref), tuple(rng.normal(size=3)), tuple(rng.normal(size=3)),
                tuple(rng.normal(size=3)), tuple(rng.normal(size=3)), 0.08, 0.1, math.radians(45))
        assert theta_triad(*args) == theta_triad(*args, (0.0, 0.0, 0.0))
