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
draws do not depend on how often streams ask for an estimate: one seed reproduces a run. Attitude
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


class _GaussMarkov:
    def __init__(self, rng: random.Random, sd: float, tau_s: float, n: int):
        self.rng, self.sd, self.n = rng, sd, n
        self.a = math.exp(-TICK_US * 1e-6 / tau_s) if tau_s > 0 else 0.0
        self.b = sd * math.sqrt(1.0 - self.a * self.a)
        self.e = [rng.gauss(0.0, sd) if sd > 0 else 0.0 for _ in range(n)]

    def tick(self):
        g = self.rng.gauss
        self.e = [self.a * x + self.b * g(0.0, 1.0) for x in self.e]


class _Drift:
    """Smooth position error with a consistent rate: e_v ~ GM(σ_v, τ/6), de_p/dt = e_v - e_p/τ."""

    def __init__(self, rng: random.Random, sd: float, tau_s: float, n: int):
        tau_v = tau_s / 6.0
        sd_v = sd / (tau_s * math.sqrt(tau_v / (tau_s + tau_v))) if sd > 0 else 0.0
        self.tau, self.dt = tau_s, TICK_US * 1e-6
        self.v = _GaussMarkov(rng, sd_v, tau_v, n)
        self.e = [rng.gauss(0.0, sd) if sd > 0 else 0.0 for _ in range(n)]
        self.rate = [0.0] * n

    def tick(self):
        self.v.tick()
        self.rate = [v - p / self.tau for v, p in zip(self.v.e, self.e)]
        self.e = [p + r * self.dt for p, r in zip(self.e, self.rate)]


class _Smoothed:
    """A Gauss-Markov process through a first-order filter (time constant ``tau_f``), σ preserved."""

    def __init__(self, rng: random.Random, sd: float, tau_s: float, n: int, tau_f: float = 1.0):
        self.x = _GaussMarkov(rng, sd * math.sqrt((tau_s + tau_f) / tau_s), tau_s, n)
        self.k = 1.0 - math.exp(-TICK_US * 1e-6 / tau_f)
        self.e = [rng.gauss(0.0, sd) if sd > 0 else 0.0 for _ in range(n)]

    def tick(self):
        self.x.tick()
        k = self.k
        self.e = [y + k * (x - y) for x, y in zip(self.x.e, self.e)]


class Estimator:
    """EKF2 stand-in: ``push(TruthSample)`` each HIL exchange, ``estimate(now_us)`` when streaming."""

    def __init__(self, origin: LocalTangent, cfg: EstimatorConfig | None = None, seed: int = 0):
        self.origin = origin
        self.cfg = cfg or EstimatorConfig()
        self._rng = random.Random(f"estimator-{seed}")
        self._buf: deque[TruthSample] = deque()
        self._next_tick_us: int | None = None
        self.configure(self.cfg)

    def configure(self, cfg: EstimatorConfig) -> None:
        """(Re)build the error processes, e.g. after a parameter change."""
        self.cfg, r = cfg, self._rng
        self._pos_ne = _Drift(r, cfg.pos_ne_sd_m, cfg.pos_tau_s, 2)
        self._pos_d = _Drift(r, cfg.pos_d_sd_m, cfg.pos_tau_s, 1)
        self._vel = _GaussMarkov(r, cfg.vel_sd_m_s, cfg.vel_tau_s, 3)
        self._tilt = _Smoothed(r, math.radians(cfg.tilt_sd_deg), cfg.att_tau_s, 2)
        self._yaw = _Smoothed(r, math.radians(cfg.yaw_sd_deg), cfg.yaw_tau_s, 1)
        self._rate = [0.0, 0.0, 0.0]

    def push(self, s: TruthSample) -> None:
        self._buf.append(s)
        if self._next_tick_us is None:
            self._next_tick_us = s.time_us + TICK_US
        while s.time_us >= self._next_tick_us:
            self._next_tick_us += TICK_US
            if self.cfg.enabled:
                for p in (self._pos_ne, self._pos_d, self._vel, self._tilt, self._yaw):
                    p.tick()
                sd = self.cfg.rate_sd_rad_s
                self._rate = [self._rng.gauss(0.0, sd) for _ in range(3)] if sd > 0 else [0.0] * 3
        # keep just enough history for the latency (plus a margin)
        horizon = s.time_us - int(self.cfg.delay_s * 1e6) - 50_000
        while len(self._buf) > 2 and self._buf[1].time_us <= horizon:
            self._buf.popleft()

    @property
    def ready(self) -> bool:
        return bool(self._buf)

    def truth_at(self, now_us: int) -> TruthSample | None:
        """Latest truth sample taken at or before ``now_us - delay`` (oldest available if none)."""
        if not self._buf:
            return None
        target = now_us - int(round(self.cfg.delay_s * 1e6))
        buf = self._buf
        while len(buf) > 1 and buf[1].time_us <= target:
            buf.popleft()
        return buf[0]

    def estimate(self, now_us: int) -> Estimate | None:
        s = self.truth_at(now_us)
        if s is None:
            return None
        n, e, d = self.origin.to_ned(s.lat_deg, s.lon_deg, s.alt_msl_m)
        v, q, w = s.vel_ned_m_s, s.q_nb, s.omega_b_rad_s
        if self.cfg.enabled:
            pne, pd, ev = self._pos_ne.e, self._pos_d.e[0], self._vel.e
            rne, rd = self._pos_ne.rate, self._pos_d.rate[0]
            n, e, d = n + pne[0], e + pne[1], d + pd
            v = (v[0] + rne[0] + ev[0], v[1] + rne[1] + ev[1], v[2] + rd + ev[2])
            t = self._tilt.e
            q = quat_mul(quat_from_rotvec((t[0], t[1], self._yaw.e[0])), q)
            r = self._rate
            w = (w[0] + r[0], w[1] + r[1], w[2] + r[2])
        lat, lon, alt = self.origin.to_geodetic(n, e, d)
        return Estimate(s.time_us, (n, e, d), v, q, w, lat, lon, alt, s.airspeed_m_s)
