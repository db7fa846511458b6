"""Sensor models of the plant: IMU, magnetometer, barometer (+ differential pressure), GPS.

Units and frames are those of PX4's HIL_SENSOR / HIL_GPS (../shared/PX4-NOTES.md): specific force
in body FRD (m/s^2), angular rate (rad/s), field in gauss, pressures in hPa, temperature in deg C,
GPS lat/lon degE7, alt mm MSL, velocities cm/s NED, eph/epv cm.

Defaults (AIRFRAME-FACTS sec. 4): IMU = Gazebo-classic iris model [IRIS] (white noise density,
bias random walk as a first-order Gauss-Markov process with its correlation time, turn-on bias);
magnetometer 4e-4 G/sqrt(Hz) [IRIS]; barometer 1 Pa RMS [BARO]; GPS = PX4 SensorGpsSim [GPSS]
Gauss-Markov errors e <- a e + amp w at the fix rate (position amp 0.8 m, a 0.76; velocity amp
0.05 m/s, a 0.54; vertical amp assumed 1.5x horizontal), 10 Hz, 110 ms delay (= EKF2_GPS_DELAY
default [EKF], so PX4's EKF2 compensates it). White-noise densities become per-sample sigmas
sigma = density * sqrt(rate).

Rates: IMU at the physics rate; magnetometer and barometer 50 Hz and GPS 10 Hz by default, each
sample held until the next (periods of 20/100 ms divide evenly into bridge periods of 1, 2, 4,
5 or 10 ms). ``fields_updated`` carries a sensor's bits on the step it was sampled.

Reproducibility: four numpy Generators spawned from one SeedSequence (IMU noise, biases,
mag/baro noise, GPS); all draws happen at fixed steps (noise in blocks of 1000 steps), never on
access, so how often a caller reads the sensors does not change the numbers. The IMU biases
(turn-on bias + Gauss-Markov random walk, exact discretisation) advance once per block (1 s at
1 kHz) and are held within it: the random-walk step per block is ~1e-4 of the white noise.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from plant import geo

ACCEL_BITS, GYRO_BITS, MAG_BITS = 0b111, 0b111000, 0b111000000
BARO_BITS = 0b1101000000000          # abs_pressure 512 | pressure_alt 2048 | temperature 4096
DIFF_PRESSURE_BIT = 1024
IMU_BITS = ACCEL_BITS | GYRO_BITS
BLOCK = 1000
NAN = float("nan")


@dataclass(frozen=True)
class SensorConfig:
    gyro_noise_density: float = 1.8665e-4     # rad/s/sqrt(Hz) [IRIS]
    gyro_random_walk: float = 3.88e-5         # rad/s^2/sqrt(Hz) [IRIS]
    gyro_bias_correlation_s: float = 1000.0   # [IRIS]
    gyro_bias_sigma: float = 0.0087           # turn-on bias sigma, rad/s [IRIS]
    accel_noise_density: float = 1.86e-3      # m/s^2/sqrt(Hz) [IRIS]
    accel_random_walk: float = 6.0e-3         # m/s^3/sqrt(Hz) [IRIS]
    accel_bias_correlation_s: float = 300.0   # [IRIS]
    accel_bias_sigma: float = 0.196           # turn-on bias sigma, m/s^2 [IRIS]
    imu_delay_s: float = 0.0
    mag_noise_density: float = 4e-4           # gauss/sqrt(Hz) [IRIS]
    mag_hz: float = 50.0
    mag_delay_s: float = 0.0
    mag_declination_deg: float = NAN          # NaN: from plant/geo.py for the home point
    mag_inclination_deg: float = NAN
    mag_strength_gauss: float = NAN
    baro_noise_pa: float = 1.0                # [BARO]
    baro_hz: float = 50.0
    baro_delay_s: float = 0.0
    diff_pressure_noise_pa: float = 1.0       # assumed, like the baro
    gps_hz: float = 10.0
    gps_delay_s: float = 0.11                 # EKF2_GPS_DELAY default [EKF]
    gps_pos_noise_m: float = 0.8              # [GPSS]
    gps_pos_corr: float = 0.76                # [GPSS]
    gps_alt_noise_m: float = 1.2              # assumed 1.5 x horizontal
    gps_vel_noise_m_s: float = 0.05           # [GPSS]
    gps_vel_corr: float = 0.54                # [GPSS]
    gps_satellites: float = 12.0              # assumed

    @classmethod
    def from_sets(cls, sets: dict[str, float]) -> "SensorConfig":
        cfg = cls(**{k: float(v) for k, v in sets.items()})
        for name in ("mag_hz", "baro_hz", "gps_hz"):
            if not getattr(cfg, name) > 0.0:
                raise ValueError(f"sensor knob {name} must be > 0")
        for name, v in cfg.__dict__.items():
            if (name.endswith(("_delay_s", "_noise_density", "_sigma", "_random_walk", "_noise_pa",
                               "_noise_m", "_noise_m_s")) and v < 0.0):
                raise ValueError(f"sensor knob {name} must be >= 0")
        if not (0.0 <= cfg.gps_pos_corr < 1.0 and 0.0 <= cfg.gps_vel_corr < 1.0):
            raise ValueError("sensor knobs gps_pos_corr/gps_vel_corr must be in [0, 1)")
        return cfg


@dataclass(frozen=True, slots=True)
class GpsFix:
    time_us: int
    lat_e7: int
    lon_e7: int
    alt_mm: int
    vel_n_cm_s: int
    vel_e_cm_s: int
    vel_d_cm_s: int
    vel_cm_s: int
    cog_cdeg: int
    eph_cm: int
    epv_cm: int
    fix_type: int
    satellites: int


@dataclass(frozen=True, slots=True)
class SensorSample:
    time_us: int
    accel_b_m_s2: tuple[float, float, float]
    gyro_b_rad_s: tuple[float, float, float]
    mag_b_gauss: tuple[float, float, float]
    abs_pressure_hpa: float
    pressure_alt_m: float
    temperature_c: float
    diff_pressure_hpa: float
    gps: GpsFix | None
    fields_updated: int


def _clamp_int(v: float, lo: int, hi: int) -> int:
    return max(lo, min(hi, int(round(v))))


def mag_field_ned(cfg: SensorConfig, lat_deg: float, lon_deg: float) -> tuple[float, float, float]:
    """Earth field for the home point, with any mag_* knob overriding its declination,
    inclination or intensity."""
    n, e, d = geo.earth_field_ned_gauss(lat_deg, lon_deg)
    h = math.hypot(n, e)
    dec = math.degrees(math.atan2(e, n)) if math.isnan(cfg.mag_declination_deg) else cfg.mag_declination_deg
    inc = math.degrees(math.atan2(d, h)) if math.isnan(cfg.mag_inclination_deg) else cfg.mag_inclination_deg
    tot = math.sqrt(n * n + e * e + d * d) if math.isnan(cfg.mag_strength_gauss) else cfg.mag_strength_gauss
    return geo.field_from_angles(dec, inc, tot)


def _gm_step(sigma_rw: float, tau: float, dt: float) -> tuple[float, float]:
    """Exact discrete first-order Gauss-Markov: b <- phi b + q w, for a process with white
    driving density sigma_rw and correlation time tau."""
    phi = math.exp(-dt / tau)
    return phi, sigma_rw * math.sqrt(0.5 * tau * (1.0 - phi * phi))


class SensorModel:
    """Produces :class:`SensorSample` values from raw plant state (``reader``, see
    plant/physics/jsbsim_io.py ``RawReader``). The plant calls :meth:`on_step` when the step index
    reaches :attr:`next_event` and :meth:`sample` when someone reads the sensors."""

    def __init__(self, cfg: SensorConfig, seed: np.random.SeedSequence, physics_hz: float,
                 frame: geo.LocalFrame, reader, noise: bool = True, airspeed_sensor: bool = False) -> None:
        self.cfg, self.hz, self.frame, self.reader = cfg, physics_hz, frame, reader
        self.noise, self.airspeed = bool(noise), bool(airspeed_sensor)
        r_imu, r_bias, r_mb, r_gps = (np.random.default_rng(s) for s in seed.spawn(4))
        self._r_imu, self._r_bias, self._r_mb, self._r_gps = r_imu, r_bias, r_mb, r_gps
        g = 1.0 if noise else 0.0
        sq = math.sqrt(physics_hz)
        self._imu_sig = np.array([cfg.accel_noise_density * sq] * 3 + [cfg.gyro_noise_density * sq] * 3) * g
        self._bias = np.concatenate([r_bias.standard_normal(3) * cfg.accel_bias_sigma,
                                     r_bias.standard_normal(3) * cfg.gyro_bias_sigma]) * g
        dtb = BLOCK / physics_hz
        pa, qa = _gm_step(cfg.accel_random_walk, cfg.accel_bias_correlation_s, dtb)
        pg, qg = _gm_step(cfg.gyro_random_walk, cfg.gyro_bias_correlation_s, dtb)
        self._bias_phi = np.array([pa] * 3 + [pg] * 3)
        self._bias_q = np.array([qa] * 3 + [qg] * 3) * g
        self.field_ned = mag_field_ned(cfg, frame.lat0, frame.lon0)
        self._mag_sig = cfg.mag_noise_density * math.sqrt(cfg.mag_hz) * g
        self._baro_sig, self._dp_sig = cfg.baro_noise_pa * g, cfg.diff_pressure_noise_pa * g
        self._div_mag = max(1, int(round(physics_hz / cfg.mag_hz)))
        self._div_baro = max(1, int(round(physics_hz / cfg.baro_hz)))
        self._div_gps = max(1, int(round(physics_hz / cfg.gps_hz)))
        self._d_imu, self._d_mag, self._d_baro = (int(round(d * physics_hz)) for d in
                                                  (cfg.imu_delay_s, cfg.mag_delay_s, cfg.baro_delay_s))
        self._d_gps = int(round(cfg.gps_delay_s * physics_hz))
        dmax = max(self._d_imu, self._d_mag, self._d_baro)
        self._hist = deque(maxlen=dmax + 1) if dmax > 0 else None
        self._gps_err = [0.0] * 6
        self._gps_amp = np.array([cfg.gps_pos_noise_m] * 2 + [cfg.gps_alt_noise_m] + [cfg.gps_vel_noise_m_s] * 3) * g
        self._gps_a = [cfg.gps_pos_corr] * 3 + [cfg.gps_vel_corr] * 3
        sd = lambda amp, a: amp / math.sqrt(1.0 - a * a)  # noqa: E731  stationary sigma
        self._eph = _clamp_int(100 * max(0.3, sd(cfg.gps_pos_noise_m * g, cfg.gps_pos_corr)), 1, 65534)
        self._epv = _clamp_int(100 * max(0.5, sd(cfg.gps_alt_noise_m * g, cfg.gps_pos_corr)), 1, 65534)
        self._gps_q: deque = deque()
        self.gps_latest: GpsFix | None = None
        self.gps_count = 0
        self.mag_k = self.baro_k = self.gps_k = -1
        self._blk0 = 0
        self._new_block()
        self.next_event = 0
        self.on_step(0)

    # ---- events -------------------------------------------------------------------------
    def _new_block(self) -> None:
        self._blk = (self._r_imu.standard_normal((BLOCK, 6)) * self._imu_sig).tolist()
        self._b = self._bias.tolist()
        self._bias = self._bias * self._bias_phi + self._bias_q * self._r_bias.standard_normal(6)

    def _state(self, delay: int):
        """Raw (imu6, euler3, alt, u_air, rho) now or ``delay`` steps ago."""
        h = self._hist
        if h is not None and delay > 0:
            return h[max(0, len(h) - 1 - delay)]
        rd = self.reader
        return rd.imu(), rd.euler(), rd.alt_msl(), rd.u_air(), rd.rho()

    def on_step(self, k: int) -> None:
        if self._hist is not None:
            rd = self.reader
            self._hist.append((rd.imu(), rd.euler(), rd.alt_msl(), rd.u_air(), rd.rho()))
        if k - self._blk0 >= BLOCK:
            self._blk0 += BLOCK
            self._new_block()
        if k % self._div_mag == 0:
            self._sample_mag(k)
        if k % self._div_baro == 0:
            self._sample_baro(k)
        if k % self._div_gps == 0:
            self._sample_gps(k)
        while self._gps_q and self._gps_q[0][0] <= k:
            self.gps_latest = self._gps_q.popleft()[1]
            self.gps_k = k
            self.gps_count += 1
        nxt = [self._blk0 + BLOCK, (k // self._div_mag + 1) * self._div_mag,
               (k // self._div_baro + 1) * self._div_baro, (k // self._div_gps + 1) * self._div_gps]
        if self._gps_q:
            nxt.append(self._gps_q[0][0])
        if self._hist is not None:
            nxt.append(k + 1)
        self.next_event = min(nxt)

    def _sample_mag(self, k: int) -> None:
        phi, th, psi = self._state(self._d_mag)[1]
        cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), math.cos(psi), math.sin(psi)
        n, e, d = self.field_ned
        x = ct * cp * n + ct * sp * e - st * d
        y = (sf * st * cp - cf * sp) * n + (sf * st * sp + cf * cp) * e + sf * ct * d
        z = (cf * st * cp + sf * sp) * n + (cf * st * sp - sf * cp) * e + cf * ct * d
        w = self._r_mb.standard_normal(3) * self._mag_sig
        self._mag = (x + float(w[0]), y + float(w[1]), z + float(w[2]))
        self.mag_k = k

    def _sample_baro(self, k: int) -> None:
        _, _, alt, u, rho = self._state(self._d_baro)
        w = self._r_mb.standard_normal(2)
        p = geo.isa_pressure_pa(alt) + self._baro_sig * float(w[0])
        self._baro = (p * 0.01, geo.pressure_altitude_m(p), geo.isa_temperature_k(alt) - 273.15)
        up = u if u > 0.0 else 0.0
        self._dp = (0.5 * rho * up * up + self._dp_sig * float(w[1])) * 0.01 if self.airspeed else 0.0
        self.baro_k = k

    def _sample_gps(self, k: int) -> None:
        lat, lon, alt, vn, ve, vd = self.reader.gps_state()
        if not math.isfinite(lat + lon + alt + vn + ve + vd):
            raise FloatingPointError(f"plant state is not finite at step {k}")
        w = self._r_gps.standard_normal(6) * self._gps_amp
        e = self._gps_err
        for i in range(6):
            e[i] = self._gps_a[i] * e[i] + float(w[i])
        la, lo, al = lat, lon, alt
        lat_m, lon_m = self.frame.geodetic_from_ned(e[0], e[1], 0.0)[:2]
        vn, ve, vd = vn + e[3], ve + e[4], vd + e[5]
        hs = math.hypot(vn, ve)
        cog = 65535 if hs < 0.1 else int(round(math.degrees(math.atan2(ve, vn)) % 360.0 * 100.0)) % 36000
        rel = k + self._d_gps
        fix = GpsFix(
            time_us=int(round(rel * 1e6 / self.hz)),
            lat_e7=int(round((la + lat_m - self.frame.lat0) * 1e7)),
            lon_e7=int(round((lo + lon_m - self.frame.lon0) * 1e7)),
            alt_mm=int(round((al - e[2]) * 1000.0)),
            vel_n_cm_s=_clamp_int(vn * 100.0, -32768, 32767),
            vel_e_cm_s=_clamp_int(ve * 100.0, -32768, 32767),
            vel_d_cm_s=_clamp_int(vd * 100.0, -32768, 32767),
            vel_cm_s=_clamp_int(hs * 100.0, 0, 65534), cog_cdeg=cog,
            eph_cm=self._eph, epv_cm=self._epv, fix_type=3, satellites=int(self.cfg.gps_satellites))
        self._gps_q.append((rel, fix))

    # ---- reading ------------------------------------------------------------------------
    def sample(self, k: int, time_us: int, since_k: int | None = None) -> SensorSample:
        """The sensors at step ``k``. ``since_k`` None: bits/GPS of this step only; otherwise
        everything updated after step ``since_k``."""
        n = self._blk[k - self._blk0]
        b = self._b
        if self._d_imu:
            ax, ay, az, p, q, r = self._state(self._d_imu)[0]
        else:
            ax, ay, az, p, q, r = self.reader.imu()
        last = k - 1 if since_k is None else since_k
        bits = IMU_BITS
        if self.mag_k > last:
            bits |= MAG_BITS
        if self.baro_k > last:
            bits |= BARO_BITS | (DIFF_PRESSURE_BIT if self.airspeed else 0)
        pa, palt, tc = self._baro
        return SensorSample(
            time_us, (ax + b[0] + n[0], ay + b[1] + n[1], az + b[2] + n[2]),
            (p + b[3] + n[3], q + b[4] + n[4], r + b[5] + n[5]), self._mag, pa, palt, tc, self._dp,
            self.gps_latest if self.gps_k > last else None, bits)
