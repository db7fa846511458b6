"""A rigid body integrated with RK4 — Eqs. (1)–(4) of the paper — for closed-loop tests of the controller.

Test-only physics: the control force acts along f̂_b with magnitude f_c, the control moment is applied
exactly (no allocation), gravity is the only non-control force.
"""

from __future__ import annotations

import numpy as np

from unicontrol_offboard.frames import GRAVITY_M_S2


def quat_mul(a, b):
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return np.array([a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
                     a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                     a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
                     a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0])


def rot_body_to_inertial(q):
    q0, q1, q2, q3 = q
    return np.array([
        [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
        [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)],
    ])


class RigidBody:
    """State x = [p_i(3), v_b(3), q(4), ω_b(3)]."""

    def __init__(self, mass, inertia, f_hat_b, gravity=True):
        self.m = float(mass)
        self.I = np.array(inertia, dtype=float)
        self.I_inv = np.linalg.inv(self.I)
        self.f_hat = np.array(f_hat_b, dtype=float)
        self.g = GRAVITY_M_S2 if gravity else 0.0

    def deriv(self, x, f_c, m_c):
        v_b, q, w = x[3:6], x[6:10], x[10:13]
        R = rot_body_to_inertial(q)
        p_dot = R @ v_b  # Eq. (1): C_bi^T v_b
        f_nc = self.m * (R.T @ np.array([0.0, 0.0, self.g]))
        v_dot = (f_nc + f_c * self.f_hat) / self.m - np.cross(w, v_b)  # Eq. (2)
        q_dot = 0.5 * quat_mul(q, np.concatenate(([0.0], w)))  # Eq. (3)
        w_dot = self.I_inv @ (np.asarray(m_c) - np.cross(w, self.I @ w))  # Eq. (4)
        return np.concatenate((p_dot, v_dot, q_dot, w_dot))

    def step(self, x, f_c, m_c, dt):
        k1 = self.deriv(x, f_c, m_c)
        k2 = self.deriv(x + 0.5 * dt * k1, f_c, m_c)
        k3 = self.deriv(x + 0.5 * dt * k2, f_c, m_c)
        k4 = self.deriv(x + dt * k3, f_c, m_c)
        y = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        y[6:10] /= np.linalg.norm(y[6:10])
        return y
