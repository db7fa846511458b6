"""The estimator's error processes, computed a block ahead, against the model drawn tick by tick with
``random.gauss`` (plant/pixhawk/estimator.py docstring), and its estimates read ahead of the truth (the lockstep
pipeline's premise, plant/pixhawk/runner.py)."""

from __future__ import annotations

import math
import random

from plant.pixhawk.estimator import Estimator, EstimatorConfig, LocalTangent, TruthSample
from plant.pixhawk.estimator_errors import TICK_US, normals

HOME = (45.5048, -73.5772, 30.0)


def test_batched_normals_are_the_gauss_calls_they_replace():
    a, b = random.Random(5), random.Random(5)
    for k in (1, 2, 3, 9, 12, 1000, 7, 0, 5):
        assert normals(a, k) == [b.gauss(0.0, 1.0) for _ in range(k)]
        assert a.gauss_next == b.gauss_next


class _Reference:
    """The error model of the module docstring, one gauss() call per draw, tick by tick."""

    def __init__(self, rng, c):
        g = rng.gauss
        dt = TICK_US * 1e-6

        def gm(sd, tau):
            a = math.exp(-dt / tau)
            return a, sd * math.sqrt(1.0 - a * a)

        tv = c.pos_tau_s / 6.0
        sd_v = lambda sd: sd / (c.pos_tau_s * math.sqrt(tv / (c.pos_tau_s + tv)))  # noqa: E731
        tilt, yaw = math.radians(c.tilt_sd_deg), math.radians(c.yaw_sd_deg)
        sx_t = tilt * math.sqrt((c.att_tau_s + 1.0) / c.att_tau_s)
        sx_y = yaw * math.sqrt((c.yaw_tau_s + 1.0) / c.yaw_tau_s)
        self.c, self.g, self.dt = c, g, dt
        self.gv_ne, self.gv_d = gm(sd_v(c.pos_ne_sd_m), tv), gm(sd_v(c.pos_d_sd_m), tv)
        self.g_v = gm(c.vel_sd_m_s, c.vel_tau_s)
        self.g_t, self.g_y = gm(sx_t, c.att_tau_s), gm(sx_y, c.yaw_tau_s)
        self.k = 1.0 - math.exp(-dt / 1.0)
        self.v = [g(0.0, sd_v(c.pos_ne_sd_m)) for _ in range(2)]
        self.p = [g(0.0, c.pos_ne_sd_m) for _ in range(2)]
        self.v.append(g(0.0, sd_v(c.pos_d_sd_m)))
        self.p.append(g(0.0, c.pos_d_sd_m))
        self.e = [g(0.0, c.vel_sd_m_s) for _ in range(3)]
        self.x = [g(0.0, sx_t) for _ in range(2)]
        self.t = [g(0.0, tilt) for _ in range(2)]
        self.x.append(g(0.0, sx_y))
        self.t.append(g(0.0, yaw))
        self.r, self.w = [0.0] * 3, [0.0] * 3

    def tick(self):
        g, (a, b), (ad, bd) = self.g, self.gv_ne, self.gv_d
        self.v = [a * self.v[0] + b * g(0.0, 1.0), a * self.v[1] + b * g(0.0, 1.0), ad * self.v[2] + bd * g(0.0, 1.0)]
        self.r = [v - p / self.c.pos_tau_s for v, p in zip(self.v, self.p)]
        self.p = [p + r * self.dt for p, r in zip(self.p, self.r)]
        a, b = self.g_v
        self.e = [a * e + b * g(0.0, 1.0) for e in self.e]
        (a, b), (ay, by) = self.g_t, self.g_y
        self.x = [a * self.x[0] + b * g(0.0, 1.0), a * self.x[1] + b * g(0.0, 1.0), ay * self.x[2] + by * g(0.0, 1.0)]
        self.t = [t + self.k * (x - t) for x, t in zip(self.x, self.t)]
        sd = self.c.rate_sd_rad_s
        self.w = [g(0.0, sd) for _ in range(3)] if sd > 0 else [0.0] * 3

    def errors(self):
        return tuple(self.p) + tuple(self.r) + tuple(self.e) + tuple(self.t) + tuple(self.w)


def test_blocks_draw_what_the_tick_by_tick_model_draws_also_across_a_reconfiguration():
    cfgs = [EstimatorConfig(), EstimatorConfig(rate_sd_rad_s=0.0, pos_tau_s=5.0), EstimatorConfig(vel_sd_m_s=0.2)]
    est = Estimator(LocalTangent(*HOME), cfgs[0], seed=3)
    rng = random.Random("estimator-3")
    ref = _Reference(rng, cfgs[0])
    ref = _Reference(rng, cfgs[0])  # the estimator configures once in __init__ and once with the same config
    est.configure(cfgs[0])
    for k in range(1, 4000):
        est.push(TruthSample(k * TICK_US, *HOME, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
        if k > 1:  # the first sample starts the tick schedule
            ref.tick()
        assert est.errors_at(k * TICK_US) == ref.errors()
        if k in (1500, 2700):  # mid-block: the rest of the block is given back to the generator
            cfg = cfgs[1 if k == 1500 else 2]
            est.configure(cfg)
            ref = _Reference(rng, cfg)


def test_the_estimate_a_period_ahead_is_known_when_the_truth_it_stands_for_is():
    origin = LocalTangent(*HOME)
    est = Estimator(origin, EstimatorConfig(delay_s=0.005), seed=1)
    for k in range(1, 400):
        t = k * 5000
        lat, lon, alt = origin.to_geodetic(0.01 * k, 0.0, -2.0)
        if k > 10:
            assert est.predictable(t, t)  # truth at t - 5 ms is here
            ahead = est.estimate(t)
        est.push(TruthSample(t, lat, lon, alt, (2.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.1, 0.0)))
        if k > 10:
            now = est.estimate(t)
            assert now == ahead  # (the same object: the cache knows it stands for the same sample and tick)
    assert not Estimator(origin, EstimatorConfig(delay_s=0.0)).predictable(5000, 5000)  # nothing pushed yet
    zero = Estimator(origin, EstimatorConfig(delay_s=0.0))
    zero.push(TruthSample(5000, *HOME, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    assert not zero.predictable(10_000, 10_000)  # no latency: the estimate at 10 ms needs the sample at 10 ms
