"""The state estimate the software Pixhawk reports: truth plus configurable error and latency.

Not a Kalman filter: it stands in for what PX4's EKF2 *delivers* in flight (issue 3 §2), so the
offboard controller sees realistic estimate quality without the plant simulating EKF2 itself.

Input: the truth the HIL bridge sends as HIL_STATE_QUATERNION (lat/lon degE7, alt mm, NED velocity
cm/s, q_nb, body rates), one sample per HIL exchange. Output at time t: the truth sample taken at or
before ``t - delay`` with these errors added:

============  =====================================================  =========================
quantity      error model (defaults)                                  source of the default
============  =====================================================  =========================
latency       ``delay_s`` = 5 ms                                      AIRFRAME-FACTS §4 E: one
                                                                      IMU/prediction step, 4-10 ms
position N,E  smooth drift, σ 0.5 m, τ 30 s                           §4 E: 0.5-2 m; GPS
                                                                      correlation time 30 s [GPSG]
position D    smooth drift, σ 0.3 m, τ 30 s                           assumed: baro+GPS fused
                                                                      height, a little tighter
velocity NED  the drift's own rate (σ ≈ 0.03 m/s) plus Gauss-Markov   §4 E: 0.1-0.3 m/s (low end:
              σ 0.05 m/s, τ 0.5 s                                     [GPSS] velocity noise 0.05)
roll, pitch   smoothed Gauss-Markov, σ 0.5 deg, τ 10 s                §4 E: 0.5-1 deg
yaw           smoothed Gauss-Markov, σ 2 deg, τ 30 s                  §4 E: 2-5 deg
body rates    white, σ 0.0013 rad/s per 4 ms tick                     gyro noise density
                                                                      1.87e-4 rad/s/√Hz [IRIS]
                                                                      × √(π/2 · 30 Hz): PX4's
                                                                      gyro low-pass
============  =====================================================  =========================

Like an EKF's, the errors are smooth and consistent, not white: the position error ``e_p`` is driven
by a velocity-like Gauss-Markov process ``e_v`` (τ_v = τ/6), ``de_p/dt = e_v - e_p/τ``, with ``e_v``'s
σ chosen so that ``e_p`` has the σ asked for (``var e_p = σ_v² τ² τ_v / (τ + τ_v)``); the reported
velocity error is ``de_p/dt`` plus a small independent part — so the estimated velocity is the rate
of the estimated position, and a controller holding the estimate still moves the real vehicle by the
slow position error, as with EKF2. Attitude errors are Gauss-Markov processes passed through a 1 s
first-order filter (input σ scaled so the output has the σ asked for).

Gauss-Markov: ``e[k+1] = a e[k] + σ sqrt(1 - a²) w[k]``, ``a = exp(-Δt/τ)``, started from its
stationary distribution. The processes advance on a fixed 250 Hz simulation-time tick, so the random
draws do not depend on how often streams ask for an estimate: one seed reproduces a run. The processes
are computed ahead a block at a time (:class:`_Errors`); since they do not depend on the truth, the
estimate at a later time is known as soon as the truth sample it stands for is (:meth:`Estimator.predictable`). Attitude
errors are small rotations about the NED axes applied as ``q_est = δq(e) ⊗ q_nb``.

Frames as PX4: position NED in metres from the local origin (the home position given at
construction: "the EKF was initialised on the ground at home"), velocity NED, ``q_nb`` Hamilton
scalar-first rotating body FRD to NED, rates in body FRD. The local tangent plane is the plant's own
(:mod:`plant.geo`), so with errors off the estimate equals the delayed truth.
"""

from __future__ import annotations

import math
import random
from collections import deque
from dataclasses import dataclass, field

TICK_US = 4000
BLOCK_TICKS = 1000  # ticks per block of precomputed errors: 4 s of simulation time
_MAX_SAMPLES = 4096  # truth samples kept at most (the latency needs a few; time that stands still adds more)
_TWOPI = 2.0 * math.pi  # as random.gauss


@dataclass
class EstimatorConfig:
    enabled: bool = True
    delay_s: float = 0.005
    pos_ne_sd_m: float = 0.5
    pos_d_sd_m: float = 0.3
    pos_tau_s: float = 30.0
    vel_sd_m_s: float = 0.05
    vel_tau_s: float = 0.5
    tilt_sd_deg: float = 0.5
    yaw_sd_deg: float = 2.0
    att_tau_s: float = 10.0
    yaw_tau_s: float = 30.0
    rate_sd_rad_s: float = 0.0013


@dataclass
class TruthSample:
    time_us: int
    lat_deg: float
    lon_deg: float
    alt_msl_m: float
    vel_ned_m_s: tuple[float, float, float]
    q_nb: tuple[float, float, float, float]
    omega_b_rad_s: tuple[float, float, float]
    airspeed_m_s: float = 0.0


@dataclass
class Estimate:
    time_us: int  # time of the truth sample the estimate stands for (PX4's timestamp_sample)
    pos_ned_m: tuple[float, float, float]
    vel_ned_m_s: tuple[float, float, float]
    q_nb: tuple[float, float, float, float]
    omega_b_rad_s: tuple[float, float, float]
    lat_deg: float
    lon_deg: float
    alt_msl_m: float
    airspeed_m_s: float = 0.0
    extra: dict = field(default_factory=dict)

    def vel_body_m_s(self) -> tuple[float, float, float]:
        """Velocity in body FRD: C_bn v_ned (the transpose of the rotation q_nb)."""
        return rotate_inverse(self.q_nb, self.vel_ned_m_s)

    def euler_rad(self) -> tuple[float, float, float]:
        return euler_from_q(self.q_nb)


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def quat_from_rotvec(v):
    ang = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if ang < 1e-12:
        return (1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2])
    s = math.sin(0.5 * ang) / ang
    return (math.cos(0.5 * ang), v[0] * s, v[1] * s, v[2] * s)


def rotate_inverse(q, v):
    """Rotate a NED vector into the body frame (q rotates body to NED)."""
    w, x, y, z = q
    return _rotate((w, -x, -y, -z), v)


def rotate(q, v):
    return _rotate(q, v)


def _rotate(q, v):
    w, x, y, z = q
    vx, vy, vz = v
    # t = 2 q_vec × v ; v' = v + w t + q_vec × t
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx))


def euler_from_q(q):
    """ZYX (yaw, pitch, roll) Euler angles of q_nb, as PX4's ATTITUDE message: (roll, pitch, yaw)."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


class LocalTangent:
    """Geodetic <-> local NED about an origin: the plant's own tangent plane (:class:`plant.geo.LocalFrame`,
    WGS-84 radii at the origin), so estimate and truth use the same local frame."""

    def __init__(self, lat0_deg: float, lon0_deg: float, alt0_m: float):
        from .geo import LocalFrame
        self.lat0, self.lon0, self.alt0 = float(lat0_deg), float(lon0_deg), float(alt0_m)
        self._frame = LocalFrame(lat0_deg, lon0_deg, alt0_m)
        self.to_ned = self._frame.ned_from_geodetic
        self.to_geodetic = self._frame.geodetic_from_ned


def _normals(rng: random.Random, k: int) -> list[float]:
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


class _Errors:
    """All error processes of the estimate, advanced together once per ``TICK_US`` tick.

    Per tick, with ``w`` standard normal draws in this order (the rate draws only when its σ > 0):

    * position drift N, E, D (module docstring): ``e_v <- a_v e_v + b_v w``, ``rate = e_v - e_p/τ``,
      ``e_p <- e_p + rate Δt``;
    * velocity N, E, D: ``e <- a e + b w``;
    * roll/pitch and yaw: a Gauss-Markov ``x <- a x + b w`` (σ scaled by √((τ + τ_f)/τ)) through the 1 s
      filter ``e <- e + k (x - e)``, so that ``e`` has the σ asked for;
    * body rates: white, ``σ w``.

    The trajectory is computed a block of ``BLOCK_TICKS`` ticks at a time (plain float arithmetic, the draws
    by :func:`_normals`), so reading it ahead costs nothing extra; the numbers are those of drawing each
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
                _normals(self._rng, (self.ticks - start) * self.per_tick)
                break
        self._blocks = []

    def _next_block(self) -> None:
        """Run the recursions for the next ``BLOCK_TICKS`` ticks (locals only: ~1 µs per tick)."""
        rng, k = self._rng, self.per_tick
        self._blocks.append((self._off + len(self._traj) - 1, rng.getstate()))
        w = _normals(rng, BLOCK_TICKS * k)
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


class Estimator:
    """EKF2 stand-in: ``push(TruthSample)`` each HIL exchange, ``estimate(now_us)`` when streaming."""

    def __init__(self, origin: LocalTangent, cfg: EstimatorConfig | None = None, seed: int = 0):
        self.origin = origin
        self.cfg = cfg or EstimatorConfig()
        self._rng = random.Random(f"estimator-{seed}")
        self._buf: deque[TruthSample] = deque()
        self._next_tick_us: int | None = None
        self._cache_sample = self._cache_key = None
        self._cache: Estimate | None = None
        self.configure(self.cfg)

    def configure(self, cfg: EstimatorConfig) -> None:
        """(Re)build the error processes, e.g. after a parameter change."""
        if getattr(self, "_err", None) is not None:
            self._err.release()
        self.cfg = cfg
        self._err = _Errors(self._rng, cfg)
        self._delay_us = int(round(cfg.delay_s * 1e6))
        self._version = getattr(self, "_version", 0) + 1

    def push(self, s: TruthSample) -> None:
        buf = self._buf
        buf.append(s)
        t = s.time_us
        if self._next_tick_us is None:
            self._next_tick_us = t + TICK_US
        if t >= self._next_tick_us:
            n = (t - self._next_tick_us) // TICK_US + 1
            self._next_tick_us += n * TICK_US
            if self.cfg.enabled:
                self._err.advance(n)
        # keep just enough history for the latency (plus a margin)
        horizon = t - int(self.cfg.delay_s * 1e6) - 50_000
        while len(buf) > 2 and buf[1].time_us <= horizon or len(buf) > _MAX_SAMPLES:
            buf.popleft()

    def _ticks_at(self, now_us: int) -> int:
        """The error ticks done at ``now_us``: those done, and those due up to ``now_us`` if it lies beyond the
        latest sample (the processes do not depend on the truth, so they can be read ahead)."""
        n, nxt = self._err.ticks, self._next_tick_us
        if nxt is not None and now_us >= nxt and self.cfg.enabled:
            n += (now_us - nxt) // TICK_US + 1
        return n

    def _errors_at(self, now_us: int) -> tuple:
        return self._err.at(self._ticks_at(now_us))

    def predictable(self, now_us: int, next_sample_us: int) -> bool:
        """Whether :meth:`estimate` at ``now_us`` is already what it will be once the samples still to come — none
        earlier than ``next_sample_us`` — have arrived: true when the sample it stands for (at or before
        ``now_us - delay``) cannot be one of them. With the default 5 ms latency and one sample per 5 ms exchange,
        the estimate at the end of a control period is known at its start."""
        return bool(self._buf) and now_us - self._delay_us < next_sample_us

    @property
    def ready(self) -> bool:
        return bool(self._buf)

    def truth_at(self, now_us: int) -> TruthSample | None:
        """Latest truth sample taken at or before ``now_us - delay`` (oldest available if none)."""
        buf = self._buf
        if not buf:
            return None
        target = now_us - self._delay_us
        if buf[0].time_us > target:
            return buf[0]
        for s in reversed(buf):  # the latest few samples: the one wanted is ~delay / exchange period back
            if s.time_us <= target:
                return s
        return buf[0]  # pragma: no cover - buf[0] qualifies

    def estimate(self, now_us: int) -> Estimate | None:
        """The estimate at ``now_us``. ``now_us`` may lie beyond the latest sample: the errors are those due at
        ``now_us``, the truth the latest sample at or before ``now_us - delay``. Repeated calls that stand for
        the same sample and error tick return the same object."""
        s = self.truth_at(now_us)
        if s is None:
            return None
        key = (self._ticks_at(now_us), self._version)
        if s is self._cache_sample and key == self._cache_key:
            return self._cache
        n, e, d = self.origin.to_ned(s.lat_deg, s.lon_deg, s.alt_msl_m)
        v, q, w = s.vel_ned_m_s, s.q_nb, s.omega_b_rad_s
        if self.cfg.enabled:
            pn, pe, pd, rn, re, rd, en, ee, ed, tr, tp, ty, wx, wy, wz = self._err.at(key[0])
            n, e, d = n + pn, e + pe, d + pd
            v = (v[0] + rn + en, v[1] + re + ee, v[2] + rd + ed)
            q = quat_mul(quat_from_rotvec((tr, tp, ty)), q)
            w = (w[0] + wx, w[1] + wy, w[2] + wz)
        lat, lon, alt = self.origin.to_geodetic(n, e, d)
        est = Estimate(s.time_us, (n, e, d), v, q, w, lat, lon, alt, s.airspeed_m_s)
        self._cache_sample, self._cache_key, self._cache = s, key, est
        return est
