"""The frame/quaternion convention of unicontrol_offboard.frames, checked against first principles."""

import math

import numpy as np
import pytest

from unicontrol_offboard import frames as fr

rng = np.random.default_rng(1)


def random_q():
    q = rng.normal(size=4)
    return tuple(q / np.linalg.norm(q))


def test_hamilton_product_basis_rules():
    i, j, k = (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1)
    assert fr.qmul(i, j) == (0, 0, 0, 1)  # ij = k
    assert fr.qmul(j, k) == (0, 1, 0, 0)  # jk = i
    assert fr.qmul(k, i) == (0, 0, 1, 0)  # ki = j
    assert fr.qmul(i, i) == (-1, 0, 0, 0)


def test_dcm_is_rotation_and_matches_quaternion_sandwich():
    for _ in range(50):
        q = random_q()
        c = np.array(fr.dcm_bi(q))
        assert np.allclose(c @ c.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(c) == pytest.approx(1.0)
        v_b = rng.normal(size=3)
        # v_i = q ⊙ v_b ⊙ q*  (q is the body attitude relative to F_i)
        v_i = fr.qmul(fr.qmul(q, (0.0, *v_b)), fr.qconj(q))[1:]
        assert np.allclose(fr.to_inertial(q, v_b), v_i, atol=1e-12)
        assert np.allclose(c.T @ v_b, v_i, atol=1e-12)
        assert np.allclose(fr.to_body(q, v_i), v_b, atol=1e-12)
        assert np.allclose(fr.mat_t_vec(fr.dcm_bi(q), v_b), v_i, atol=1e-12)
        assert np.allclose(fr.matvec(fr.dcm_bi(q), v_i), v_b, atol=1e-12)


def test_euler_round_trip_and_meaning():
    for _ in range(50):
        r, p, y = rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5), rng.uniform(-3.1, 3.1)
        assert np.allclose(fr.euler_from_q(fr.q_from_euler(r, p, y)), (r, p, y), atol=1e-9)
    # a 90° yaw points the body x axis east (NED)
    q = fr.q_from_euler(0.0, 0.0, math.pi / 2)
    assert np.allclose(fr.to_inertial(q, (1, 0, 0)), (0, 1, 0), atol=1e-12)
    # a positive pitch raises the nose: body x gets a negative (up) NED z component
    q = fr.q_from_euler(0.0, 0.3, 0.0)
    assert fr.to_inertial(q, (1, 0, 0))[2] < 0
    # a positive roll lowers the right wing: body y gets a positive (down) z component
    q = fr.q_from_euler(0.3, 0.0, 0.0)
    assert fr.to_inertial(q, (0, 1, 0))[2] > 0


def test_kinematics_eq3_rotates_about_body_axis():
    # integrating q̇ = ½ q ⊙ ω_b for a body-x rate from a yawed attitude must give yaw then roll
    q = fr.q_from_euler(0.0, 0.0, 0.7)
    w = (1.0, 0.0, 0.0)
    dt = 1e-4
    for _ in range(5000):  # 0.5 s at 1 rad/s
        dq = fr.qmul(q, (0.0, *w))
        q = fr.qnormalize(tuple(a + 0.5 * dt * b for a, b in zip(q, dq)))
    assert np.allclose(fr.euler_from_q(q), (0.5, 0.0, 0.7), atol=1e-4)


def test_rotation_angle_precise_near_zero_and_pi():
    tiny = 1e-9
    q = fr.q_from_axis_angle((0, 0, 1), tiny)
    assert fr.rotation_angle(q) == pytest.approx(tiny, rel=1e-6)
    assert fr.rotation_angle(fr.q_from_axis_angle((1, 0, 0), math.pi)) == pytest.approx(math.pi)


def test_wrap_pi():
    assert fr.wrap_pi(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert fr.wrap_pi(-3 * math.pi / 2) == pytest.approx(math.pi / 2)
