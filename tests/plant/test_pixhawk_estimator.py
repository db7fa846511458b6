"""The EKF2 stand-in: latency, error statistics against the configured sigmas, reproducibility, frames."""

from __future__ import annotations

import math
import statistics

import pytest

from plant.pixhawk.estimator import Estimator, EstimatorConfig, LocalTangent, TruthSample
from plant.rotations import euler_from_q, quat_mul

HOME = (45.5048, -73.5772, 30.0)


def _truth(t_us: int, origin: LocalTangent) -> TruthSample:
    """A vehicle flying north at 3 m/s, climbing 1 m/s, yawed 30 deg."""
    t = t_us * 1e-6
    lat, lon, alt = origin.to_geodetic(3.0 * t, 0.0, -1.0 * t)
    yaw = math.radians(30.0)
    return TruthSample(t_us, lat, lon, alt, (3.0, 0.0, -1.0), (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)),
                       (0.0, 0.0, 0.0), 3.2)


def test_without_errors_the_estimate_is_the_truth_delayed():
    origin = LocalTangent(*HOME)
    est = Estimator(origin, EstimatorConfig(enabled=False, delay_s=0.005))
    for k in range(1, 2001):
        est.push(_truth(k * 1000, origin))
    e = est.estimate(2_000_000)
    assert e.time_us == 1_995_000
    assert e.pos_ned_m == pytest.approx((3.0 * 1.995, 0.0, -1.995), abs=1e-6)
    assert e.vel_ned_m_s == (3.0, 0.0, -1.0)
    assert math.degrees(e.euler_rad()[2]) == pytest.approx(30.0)
    vb = e.vel_body_m_s()  # body FRD: yawed 30 deg right, so the northward velocity has a -y component
    assert vb == pytest.approx((3.0 * math.cos(math.radians(30)), -3.0 * math.sin(math.radians(30)), -1.0))
    assert e.alt_msl_m == pytest.approx(HOME[2] + 1.995, abs=1e-6)


def _errors(cfg, seed, n, every=50):
    """Estimate minus truth (the same, delayed sample) every ``every`` steps of a 1 kHz run."""
    origin = LocalTangent(*HOME)
    est = Estimator(origin, cfg, seed=seed)
    out = {k: [] for k in ("n", "d", "vn", "roll", "yaw", "p")}
    for k in range(1, n + 1):
        est.push(_truth(k * 1000, origin))
        if k % every == 0:
            e = est.estimate(k * 1000)
            tr = est.truth_at(k * 1000)
            pn, _, pd = origin.to_ned(tr.lat_deg, tr.lon_deg, tr.alt_msl_m)
            out["n"].append(e.pos_ned_m[0] - pn)
            out["d"].append(e.pos_ned_m[2] - pd)
            out["vn"].append(e.vel_ned_m_s[0] - tr.vel_ned_m_s[0])
            dq = quat_mul(e.q_nb, (tr.q_nb[0], -tr.q_nb[1], -tr.q_nb[2], -tr.q_nb[3]))
            r, _, y = euler_from_q(dq)
            out["roll"].append(math.degrees(r))
            out["yaw"].append(math.degrees(y))
            out["p"].append(e.omega_b_rad_s[0])
    return out


def test_error_statistics_follow_the_configuration_and_the_seed():
    cfg = EstimatorConfig(pos_ne_sd_m=0.5, pos_d_sd_m=0.3, pos_tau_s=0.3, vel_sd_m_s=0.05, vel_tau_s=0.2,
                          tilt_sd_deg=0.5, yaw_sd_deg=2.0, att_tau_s=0.3, yaw_tau_s=0.3, rate_sd_rad_s=0.002)
    a = _errors(cfg, 1, 200_000)  # 200 s
    assert statistics.pstdev(a["n"]) == pytest.approx(0.5, rel=0.2)
    assert statistics.pstdev(a["d"]) == pytest.approx(0.3, rel=0.2)
    assert statistics.pstdev(a["roll"]) == pytest.approx(0.5, rel=0.2)
    assert statistics.pstdev(a["yaw"]) == pytest.approx(2.0, rel=0.2)
    assert statistics.pstdev(a["p"]) == pytest.approx(0.002, rel=0.1)
    assert statistics.pstdev(a["vn"]) > 0.05  # the drift's rate adds to the independent part
    assert abs(statistics.fmean(a["n"])) < 0.15
    assert _errors(cfg, 1, 25_000)["n"] == a["n"][:500], "same seed, same errors"
    assert _errors(cfg, 2, 25_000)["n"] != a["n"][:500]


def test_velocity_error_is_the_rate_of_the_position_error():
    """EKF-like consistency: with no independent velocity error, v_est - v = d(p_est - p)/dt."""
    cfg = EstimatorConfig(delay_s=0.0, vel_sd_m_s=0.0, pos_tau_s=5.0)
    out = _errors(cfg, 3, 20_000, every=4)  # one sample per 4 ms error tick
    rate = [(b - a) / 0.004 for a, b in zip(out["n"], out["n"][1:])]
    assert max(abs(r - v) for r, v in zip(rate, out["vn"][1:])) < 1e-6
    assert statistics.pstdev(out["vn"]) > 0.01


def test_position_has_no_steps_at_the_hil_message_resolution():
    """The HIL truth arrives in 1e-7 deg (1.1 cm) steps; the estimate, like EKF2's, is smooth and within half a
    step of the exact position (errors off), where the raw message walks a 1.1 cm staircase."""
    origin = LocalTangent(*HOME)
    est = Estimator(origin, EstimatorConfig(enabled=False, delay_s=0.0))
    exact, raw, out = [], [], []
    for k in range(1, 4001):  # 4 s at 1 kHz, drifting north at 3 cm/s and east at 1 cm/s, as a hover does
        t = k * 1e-3
        n, e = 0.03 * t, 0.01 * math.sin(t)
        lat, lon, alt = origin.to_geodetic(n, e, -5.0)
        ve = 0.01 * math.cos(t)
        msg = TruthSample(k * 1000, round(lat * 1e7) * 1e-7, round(lon * 1e7) * 1e-7, round(alt * 1e3) * 1e-3,
                          (round(0.03 * 100) / 100, round(ve * 100) / 100, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        est.push(msg)
        exact.append((n, e))
        raw.append(origin.to_ned(msg.lat_deg, msg.lon_deg, msg.alt_msl_m)[:2])
        out.append(est.estimate(k * 1000).pos_ned_m[:2])
    steps = lambda xs, i: max(abs(b[i] - a[i]) for a, b in zip(xs, xs[1:]))
    assert steps(raw, 0) > 0.01  # the message itself steps by a quantum (1.1 cm north)
    assert steps(out, 0) < 1e-3 and steps(out, 1) < 1e-3  # the estimate moves by < 1 mm per ms
    late = range(1000, 4000)  # after the first second (the blend starts from the first message)
    assert max(abs(out[i][0] - exact[i][0]) for i in late) < 0.006
    assert max(abs(out[i][1] - exact[i][1]) for i in late) < 0.006


def test_position_blend_reseeds_on_a_jump():
    """A truth that jumps (a plant reset, a new initial condition) is followed at once, not blended towards."""
    origin = LocalTangent(*HOME)
    est = Estimator(origin, EstimatorConfig(enabled=False, delay_s=0.0))
    for k, n in ((1, 0.0), (2, 0.0), (3, 50.0), (4, 50.0)):
        lat, lon, alt = origin.to_geodetic(n, 0.0, -5.0)
        est.push(TruthSample(k * 1000, lat, lon, alt, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    assert est.estimate(4000).pos_ned_m[0] == pytest.approx(50.0, abs=1e-6)
