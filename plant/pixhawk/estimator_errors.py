"""The estimator's error processes (plant/pixhawk/estimator.py), advanced together once per 4 ms tick and computed a
block of ticks ahead: they do not depend on the truth, so the estimate at a later time is known as soon as
the truth sample it stands for is.

The draws are ``random.gauss`` values of the estimator's ``random.Random`` in the order the model draws
them tick by tick (:func:`normals` reproduces ``gauss`` exactly, pair cache included): one seed gives the
same errors as drawing each value when its tick comes (tests/plant/test_estimator_blocks.py).
"""

from __future__ import annotations

import math
import random

TICK_US = 4000
BLOCK_TICKS = 1000  # ticks per block of precomputed errors: 4 s of simulation time
_TWOPI = 2.0 * math.pi  # as random.gauss


def normals(rng: random.Random, k: int) -> list[float]:
    """``k`` values of ``rng.gauss(0.0, 1.0)``, as ``k`` calls would return them (the same uniforms and
    formula, the pair cache ``gauss_next`` included), at a third of the cost."""
    out: list[float] = []
    if k <= 0:
        return out
    if rng.gauss_next is not None:
        out.append(rng.gauss_next)
        rng.gauss_next = None
    r, append, cos, sin, log, sqrt = rng.random, out.append, math.cos, math.sin, math.log, math.sqrt
    while len(out) < k:
        x2pi = r() * _TWOPI
        g2rad = sqrt(-2.0 * log(1.0 - r()))
        append(cos(x2pi) * g2rad)
        append(sin(x2pi) * g2rad)
    if len(out) > k:
        rng.gauss_next = out.pop()
    return out


class ErrorProcesses:
    """All error processes of the estimate, advanced together once per ``TICK_US`` tick.

    Per tick, with ``w`` standard normal draws in this order (the rate draws only when its σ > 0):

    * position drift N, E, D (module docstring): ``e_v <- a_v e_v + b_v w``, ``rate = e_v - e_p/τ``,
      ``e_p <- e_p + rate Δt``;
    * velocity N, E, D: ``e <- a e + b w``;
    * roll/pitch and yaw: a Gauss-Markov ``x <- a x + b w`` (σ scaled by √((τ + τ_f)/τ)) through the 1 s
      filter ``e <- e + k (x - e)``, so that ``e`` has the σ asked for;
    * body rates: white, ``σ w``.

    The trajectory is computed a block of ``BLOCK_TICKS`` ticks at a time (plain float arithmetic, the draws
    by :func:`normals`), so reading it ahead costs nothing extra; the numbers are those of drawing each
    value with ``rng.gauss`` tick by tick. :meth:`release` puts the generator back where tick-by-tick drawing
    would have left it (a reconfiguration then draws what it drew before)."""

    def __init__(self, rng: random.Random, cfg: "EstimatorConfig"):
        self._rng = rng
        dt = TICK_US * 1e-6

        def gm(sd, tau):
            a = math.exp(-dt / tau) if tau > 0 else 0.0
            return a, sd * math.sqrt(1.0 - a * a)

        def drift(sd, tau):
            tau_v = tau / 6.0
            sd_v = sd / (tau * math.sqrt(tau_v / (tau + tau_v))) if sd > 0 else 0.0
            return gm(sd_v, tau_v) + (sd_v,)

        def smoothed(sd, tau, tau_f=1.0):
            sd_x = sd * math.sqrt((tau + tau_f) / tau)
            return gm(sd_x, tau) + (sd_x, 1.0 - math.exp(-dt / tau_f))

        tilt, yaw = math.radians(cfg.tilt_sd_deg), math.radians(cfg.yaw_sd_deg)
        self.dt, self.tau = dt, cfg.pos_tau_s
        self.a_vne, self.b_vne, sd_vne = drift(cfg.pos_ne_sd_m, cfg.pos_tau_s)
        self.a_vd, self.b_vd, sd_vd = drift(cfg.pos_d_sd_m, cfg.pos_tau_s)
        self.a_v, self.b_v = gm(cfg.vel_sd_m_s, cfg.vel_tau_s)
        self.a_t, self.b_t, sd_t, self.k_t = smoothed(tilt, cfg.att_tau_s)
        self.a_y, self.b_y, sd_y, self.k_y = smoothed(yaw, cfg.yaw_tau_s)
        self.sd_rate = cfg.rate_sd_rad_s
        self.per_tick = 12 if self.sd_rate > 0 else 9
        # each process starts from its stationary distribution, drawn in this order (none for a zero σ):
        # drift velocity N, E; drift position N, E; drift velocity D; drift position D; velocity N, E, D;
        # roll/pitch GM input, roll/pitch error, yaw GM input, yaw error
        g = rng.gauss
        vn, ve = (g(0.0, sd_vne) if sd_vne > 0 else 0.0 for _ in range(2))
        pn, pe = (g(0.0, cfg.pos_ne_sd_m) if cfg.pos_ne_sd_m > 0 else 0.0 for _ in range(2))
        vd = g(0.0, sd_vd) if sd_vd > 0 else 0.0
        pd = g(0.0, cfg.pos_d_sd_m) if cfg.pos_d_sd_m > 0 else 0.0
        en, ee, ed = (g(0.0, cfg.vel_sd_m_s) if cfg.vel_sd_m_s > 0 else 0.0 for _ in range(3))
        xr, xp = (g(0.0, sd_t) if sd_t > 0 else 0.0 for _ in range(2))
        tr, tp = (g(0.0, tilt) if tilt > 0 else 0.0 for _ in range(2))
        xy = g(0.0, sd_y) if sd_y > 0 else 0.0
        ty = g(0.0, yaw) if yaw > 0 else 0.0
        self._state = (vn, ve, vd, pn, pe, pd, en, ee, ed, xr, xp, tr, tp, xy, ty)  # after the last entry
        # _traj[j]: the errors after _off + j ticks, (pn, pe, pd, rn, re, rd, en, ee, ed, tr, tp, ty, wx, wy, wz)
        self._traj = [(pn, pe, pd, 0.0, 0.0, 0.0, en, ee, ed, tr, tp, ty, 0.0, 0.0, 0.0)]
        self._off = 0
        self._blocks: list[tuple[int, object]] = []  # (first tick of a block, generator state before it)
        self.ticks = 0

    def at(self, n: int) -> tuple:
        """The errors after ``n`` ticks (``n`` ≥ the ticks done)."""
        j = n - self._off
        traj = self._traj
        while j >= len(traj):
            self._next_block()
        return traj[j]

    def advance(self, n: int) -> None:
        """``n`` more ticks done; what lies before them is forgotten."""
        self.ticks += n
        j = self.ticks - self._off
        if j > 2 * BLOCK_TICKS:
            del self._traj[:j]
            self._off += j
            self._blocks = [b for b in self._blocks if b[0] + BLOCK_TICKS > self.ticks]

    def release(self) -> None:
        """Leave the generator where drawing tick by tick up to the ticks done would have left it."""
        for start, state in reversed(self._blocks):
            if start <= self.ticks:
                self._rng.setstate(state)
                normals(self._rng, (self.ticks - start) * self.per_tick)
                break
        self._blocks = []

    def _next_block(self) -> None:
        """Run the recursions for the next ``BLOCK_TICKS`` ticks (locals only: ~1 µs per tick)."""
        rng, k = self._rng, self.per_tick
        self._blocks.append((self._off + len(self._traj) - 1, rng.getstate()))
        w = normals(rng, BLOCK_TICKS * k)
        append = self._traj.append
        vn, ve, vd, pn, pe, pd, en, ee, ed, xr, xp, tr, tp, xy, ty = self._state
        a_vne, b_vne, a_vd, b_vd = self.a_vne, self.b_vne, self.a_vd, self.b_vd
        a_v, b_v, a_t, b_t, k_t, a_y, b_y, k_y = self.a_v, self.b_v, self.a_t, self.b_t, self.k_t, \
            self.a_y, self.b_y, self.k_y
        dt, tau, sd = self.dt, self.tau, self.sd_rate
        wx = wy = wz = 0.0
        for i in range(0, BLOCK_TICKS * k, k):
            vn = a_vne * vn + b_vne * w[i]
            ve = a_vne * ve + b_vne * w[i + 1]
            vd = a_vd * vd + b_vd * w[i + 2]
            rn, re, rd = vn - pn / tau, ve - pe / tau, vd - pd / tau
            pn += rn * dt
            pe += re * dt
            pd += rd * dt
            en = a_v * en + b_v * w[i + 3]
            ee = a_v * ee + b_v * w[i + 4]
            ed = a_v * ed + b_v * w[i + 5]
            xr = a_t * xr + b_t * w[i + 6]
            xp = a_t * xp + b_t * w[i + 7]
            tr += k_t * (xr - tr)
            tp += k_t * (xp - tp)
            xy = a_y * xy + b_y * w[i + 8]
            ty += k_y * (xy - ty)
            if k == 12:
                wx, wy, wz = sd * w[i + 9], sd * w[i + 10], sd * w[i + 11]
            append((pn, pe, pd, rn, re, rd, en, ee, ed, tr, tp, ty, wx, wy, wz))
        self._state = (vn, ve, vd, pn, pe, pd, en, ee, ed, xr, xp, tr, tp, xy, ty)
