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

Position resolution: the truth arrives at HIL_STATE_QUATERNION's resolution (lat/lon 1e-7 deg = 1.1 cm north,
0.8 cm east here; alt 1 mm; velocity 1 cm/s). EKF2 fuses GPS of that resolution with the IMU, so its position
has no 1 cm steps; here the truth position is likewise blended with the integrated truth velocity
(complementary filter, ``p ← p + v Δt + (Δt/τ)(p_msg − p − v Δt)``, τ = 1 s; it re-seeds on a jump over
1 m or a gap over 0.5 s). What is left is under half a quantum and smooth, not a staircase.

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
are computed ahead a block at a time (:mod:`plant.estimator_errors`); since they do not depend on the truth, the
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

from plant.pixhawk.estimator_errors import TICK_US, ErrorProcesses
from plant.rotations import euler_from_q, quat_from_rotvec, quat_mul, rotate_inverse

_MAX_SAMPLES = 4096  # truth samples kept at most (the latency needs a few; time that stands still adds more)
SMOOTH_TAU_S = 1.0  # position blend time constant (module docstring, "Position resolution")
SMOOTH_RESEED_M = 1.0
SMOOTH_RESEED_GAP_S = 0.5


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
    pos_ned_m: tuple[float, float, float] | None = None  # set by Estimator.push: the blended position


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


class LocalTangent:
    """Geodetic <-> local NED about an origin: the plant's own tangent plane (:class:`plant.geo.LocalFrame`,
    WGS-84 radii at the origin), so estimate and truth use the same local frame."""

    def __init__(self, lat0_deg: float, lon0_deg: float, alt0_m: float):
        from plant.geo import LocalFrame
        self.lat0, self.lon0, self.alt0 = float(lat0_deg), float(lon0_deg), float(alt0_m)
        self._frame = LocalFrame(lat0_deg, lon0_deg, alt0_m)
        self.to_ned = self._frame.ned_from_geodetic
        self.to_geodetic = self._frame.geodetic_from_ned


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
        self._smooth: tuple[int, tuple[float, float, float]] | None = None  # (time, blended NED position)
        self.configure(self.cfg)

    def configure(self, cfg: EstimatorConfig) -> None:
        """(Re)build the error processes, e.g. after a parameter change."""
        if getattr(self, "_err", None) is not None:
            self._err.release()
        self.cfg = cfg
        self._err = ErrorProcesses(self._rng, cfg)
        self._delay_us = int(round(cfg.delay_s * 1e6))
        self._version = getattr(self, "_version", 0) + 1

    def _blend(self, s: TruthSample) -> tuple[float, float, float]:
        """The sample's position at below the message's resolution (module docstring, "Position resolution")."""
        p_msg = self.origin.to_ned(s.lat_deg, s.lon_deg, s.alt_msl_m)
        prev = self._smooth
        if prev is not None:
            dt = (s.time_us - prev[0]) * 1e-6
            if 0.0 <= dt <= SMOOTH_RESEED_GAP_S:
                v = s.vel_ned_m_s
                pred = [prev[1][i] + v[i] * dt for i in range(3)]
                r = [p_msg[i] - pred[i] for i in range(3)]
                if r[0] * r[0] + r[1] * r[1] + r[2] * r[2] <= SMOOTH_RESEED_M * SMOOTH_RESEED_M:
                    k = min(1.0, dt / SMOOTH_TAU_S)
                    return (pred[0] + k * r[0], pred[1] + k * r[1], pred[2] + k * r[2])
        return tuple(p_msg)

    def push(self, s: TruthSample) -> None:
        s.pos_ned_m = self._blend(s)
        self._smooth = (s.time_us, s.pos_ned_m)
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

    def errors_at(self, now_us: int) -> tuple:
        """The error processes' values at ``now_us`` (read ahead when it lies beyond the latest sample)."""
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
        n, e, d = s.pos_ned_m if s.pos_ned_m is not None else self.origin.to_ned(s.lat_deg, s.lon_deg, s.alt_msl_m)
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
