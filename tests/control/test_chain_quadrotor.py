"""Controller → allocation → rotors → rigid body: the whole offboard chain against an independent
quadrotor model (rotor thrust k_t u² along −z at the Table 1 positions, reaction torque ±k_q u²), with
first-order motor lag. Checks that allocation signs and the controller agree with the paper's geometry:
the vehicle climbs to, and holds, the reference, and flies a rolling flip back to level."""

import math

import numpy as np

from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.control import Reference, State, UnifiedController
from unicontrol_offboard.missions.loader import load_mission
from unicontrol_offboard.missions.segments import SegmentContext

from .rigid_body import RigidBody


class QuadPlant:
    def __init__(self, af, tau_s=0.03):
        self.af = af
        self.body = RigidBody(af.mass_kg, af.inertia_kg_m2, (0.0, 0.0, 0.0))
        self.pos = np.array([r.position_m for r in af.rotors])
        self.spin = np.array([r.spin for r in af.rotors], dtype=float)
        self.kt, self.kq = af.propeller.k_t(), af.propeller.k_q()
        p = af.propeller
        self.rpm = np.full(4, math.sqrt(af.weight_n / 4 / self.kt))
        self.idle, self.max = p.idle_rpm, p.max_rpm
        self.tau = tau_s

    def step(self, x, u_norm, dt):
        cmd = self.idle + np.clip(u_norm, 0, 1) * (self.max - self.idle)
        self.rpm += (cmd - self.rpm) * (1 - math.exp(-dt / self.tau))
        thrust = self.kt * self.rpm ** 2
        f = np.array([0.0, 0.0, -thrust.sum()])
        m = np.zeros(3)
        for j in range(4):
            m += np.cross(self.pos[j], [0.0, 0.0, -thrust[j]])
            m += self.spin[j] * self.kq * self.rpm[j] ** 2 * np.array([0.0, 0.0, -1.0])  # ±k_q u² f̂_b
        self.body.f_hat = f / max(np.linalg.norm(f), 1e-9)
        return self.body.step(x, float(np.linalg.norm(f)), m, dt)


def run(mission_name, t_end):
    af = load_airframe("quadrotor")
    m = load_mission(mission_name)
    ctl = UnifiedController(af, gains=af.gains.with_values(**m.gains))
    alloc = make_allocator(af)
    plant = QuadPlant(af)
    x = np.zeros(13)
    x[2], x[6] = -15.0, 1.0
    segs = m.segments
    k, t_seg0 = 0, 0.0
    st = State(p_i=tuple(x[0:3]), q=tuple(x[6:10]))
    segs[0].begin(SegmentContext(st, 0.0))
    dt = 0.005
    hist = []
    for n in range(int(t_end / dt)):
        t = n * dt
        st = State(p_i=tuple(map(float, x[0:3])), v_b=tuple(map(float, x[3:6])), q=tuple(map(float, x[6:10])),
                   omega_b=tuple(map(float, x[10:13])), time_s=t)
        while segs[k].done(t - t_seg0, st) and k + 1 < len(segs):
            ctx = segs[k].context_after(st)
            k, t_seg0 = k + 1, t
            segs[k].begin(ctx)
        ref = segs[k].reference(t - t_seg0, st)
        out = ctl.update(st, ref, dt)
        a = alloc.allocate(out.f_c, out.m_c, st.v_b, dt)
        assert all(0.0 <= u <= 1.0 for u in a.normalized)
        hist.append((t, k, x.copy(), ref))
        for _ in range(5):
            x = plant.step(x, np.array(a.normalized), dt / 5)
    return hist


def test_chain_hover_and_rolling_flip_case1():
    hist = run("quad_rolling_flip_case1", 2.0 + 1.1 + 6.0)
    t = np.array([h[0] for h in hist])
    xs = np.array([h[2] for h in hist])
    wx = xs[:, 10]
    rolled = np.degrees(np.sum(wx[:-1] * np.diff(t)))
    assert rolled > 340.0, rolled  # a full roll happened
    q_end = tuple(xs[-1, 6:10])
    roll, pitch, _ = fr.euler_from_q(q_end)
    assert abs(math.degrees(roll)) < 3 and abs(math.degrees(pitch)) < 3  # back to level
    p_ref_end = np.array(hist[-1][3].p_i)
    assert np.linalg.norm(xs[-1, 0:3] - p_ref_end) < 0.5  # back at the reference position
    drop = xs[:, 2].max() - (-15.0)
    assert 0.0 < drop < 5.0
