"""The agile fixed-wing JSBSim model: cruise trim and altitude hold, hover nose-up on the
propeller with slipstream control power at zero airspeed, no NaN at any attitude."""

from __future__ import annotations

import math

import numpy as np
import pytest

from plant.physics.model import Plant, PlantConfig
from plant.physics.trim import trim_level

G = 9.80665
M = 0.45
IYY, IXX, IZZ = 0.015940, 0.003922, 0.019340
CRUISE_M_S = 9.0


def euler(q):
    w, x, y, z = q
    phi = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    th = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    return phi, th


def test_cruise_trim_matches_published_mcfoamy_trims():
    p = Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:50:9", sensor_noise=False))
    tr = p.trim
    assert tr is not None and tr.residual < 1e-6
    # [GT]: level trim alpha 10.5 deg at 9 m/s (7.5 deg at 11 m/s); ours from the strip model
    assert math.degrees(tr.alpha_rad) == pytest.approx(10.5, abs=1.5)
    thr, ail, elev, rud = tr.controls
    assert 0.2 < thr < 0.7 and abs(ail) < 0.2 and -0.3 < elev < 0.0 and abs(rud) < 0.3
    assert 0.5 < tr.thrust_n < 1.5             # L/D ~ 5 for this draggy aerobatic airframe
    slow = trim_level(p, 7.0)
    assert math.degrees(slow.alpha_rad) > math.degrees(tr.alpha_rad)   # [LC] 11.9 deg, [GT] 15.5 deg at 7 m/s


def test_cruise_holds_altitude_for_10_s_with_a_trivial_wings_leveller():
    p = Plant(PlantConfig(airframe="agile_fixed_wing", initial=f"air:60:{CRUISE_M_S}", sensor_noise=False,
                          wind="turb:2"))
    thr, ail, elev, rud = p.trim.controls
    p.set_actuators(p.trim.controls, True)
    h0 = -p.truth.pos_ned_m[2]
    hs, vs = [], []
    for k in range(10000):
        if k % 5 == 0:                       # 200 Hz: roll hold only (spiral mode is unstable)
            tr = p.truth
            phi, _ = euler(tr.q_nb)
            a = ail + max(-0.5, min(0.5, 1.0 * phi + 0.2 * tr.omega_b_rad_s[0]))
            e = elev - (0.1 if k < 200 else 0.0)   # and a 0.2 s elevator pulse to excite the phugoid
            p.set_actuators([thr, a, e, rud], True)
        p.step()
        if k % 100 == 0:
            hs.append(-p.truth.pos_ned_m[2] - h0)
            vs.append(p.truth.airspeed_m_s)
    assert max(hs) - min(hs) > 0.2           # the pulse did something
    assert max(map(abs, hs)) < 3.0
    assert max(abs(v - CRUISE_M_S) for v in vs) < 1.5


def _accels(p, controls):
    p.set_actuators(controls, True, prime=True)
    f = p.fdm
    return np.array([f["accelerations/udot-ft_sec2"] * 0.3048, f["accelerations/pdot-rad_sec2"],
                     f["accelerations/qdot-rad_sec2"], f["accelerations/rdot-rad_sec2"]])


def test_hover_nose_up_thrust_exceeds_weight_and_slipstream_gives_control_power():
    p = Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:50:0", sensor_noise=False))
    assert p.trim is None
    _, th = euler(p.truth.q_nb)
    assert math.degrees(th) == pytest.approx(90.0, abs=0.1) and p.truth.airspeed_m_s < 1e-6
    base = _accels(p, [0.8, 0.0, 0.0, 0.0])
    assert p.fdm["propulsion/prop/thrust-N"] > 1.5 * M * G and base[0] > 3.0
    d_elev = (_accels(p, [0.8, 0.0, 0.2, 0.0]) - base)[2] * IYY / 10.0    # N m per deg (0.2 x 50 deg)
    d_ail = (_accels(p, [0.8, 0.2, 0.0, 0.0]) - base)[1] * IXX / 6.0
    d_rud = (_accels(p, [0.8, 0.0, 0.0, 0.2]) - base)[3] * IZZ / 10.0
    # positive deflections push along Table 1 d_3, d_2, d_4: nose down, roll left, yaw left
    assert d_elev < -0.005 and d_ail < -0.001 and d_rud < -0.003
    assert abs(d_elev) > 0.5 * 0.54 * 4.0034e-4 * (2 * 7.17 / (1.2215 * 0.0507))  # >= half of Table 1 c_3 model
    # a hover trim exists inside the limits: aileron against the propeller torque
    x = np.array([0.55, 0.0, 0.0, 0.0])
    for _ in range(12):
        r = _accels(p, list(x))
        jac = np.column_stack([(_accels(p, list(x + 1e-5 * e)) - r) / 1e-5 for e in np.eye(4)])
        x = x - np.linalg.solve(jac, r)
    assert np.max(np.abs(_accels(p, list(x)))) < 1e-6
    assert 0.45 < x[0] < 0.75 and -0.8 < x[1] < 0.0 and abs(x[2]) < 0.2 and abs(x[3]) < 0.2
    # and it hangs there for a second, open loop (drifts slowly, no divergence)
    p.set_actuators(list(x), True, prime=True)
    for _ in range(1000):
        p.step()
    assert abs(math.degrees(euler(p.truth.q_nb)[1]) - 90.0) < 10.0 and p.truth.airspeed_m_s < 1.5


ATTITUDES = [
    # name, (phi, theta, psi) deg, (u, v, w) m/s body, (p, q, r) rad/s
    ("alpha90", (0, 0, 0), (0.0, 0.0, 9.0), (0, 0, 0)),
    ("backwards", (0, 0, 0), (-8.0, 0.0, 0.0), (0, 0, 0)),
    ("inverted", (180, 5, 0), (9.0, 0.0, 1.0), (0, 0, 0)),
    ("knife_edge", (90, 0, 30), (9.0, 0.0, 0.0), (0, 0, 0)),
    ("tumbling", (37, -61, 123), (3.0, -4.0, 5.0), (12.0, -9.0, 7.0)),
    ("vertical_down", (0, -90, 0), (15.0, 0.0, 0.0), (0, 20.0, 0)),
    ("sideways", (0, 0, 0), (0.0, 12.0, 0.0), (-5.0, 0, 15.0)),
    ("falling_stopped", (10, 80, 0), (0.0, 0.0, 0.0), (0, 0, 0)),
]


@pytest.mark.parametrize("i", range(len(ATTITUDES)), ids=[a[0] for a in ATTITUDES])
def test_any_attitude_gives_finite_forces_for_2_s(i):
    name, eul, uvw, pqr = ATTITUDES[i]
    p = Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:200:0", seed=i))
    f = p.fdm
    for k, v in zip(("phi-deg", "theta-deg", "psi-true-deg"), eul):
        f[f"ic/{k}"] = v
    for k, v in zip(("u-fps", "v-fps", "w-fps"), uvw):
        f[f"ic/{k}"] = v / 0.3048
    for k, v in zip(("p-rad_sec", "q-rad_sec", "r-rad_sec"), pqr):
        f[f"ic/{k}"] = v
    f.run_ic()
    rng = np.random.default_rng(1)
    for k in range(2000):
        if k % 50 == 0:  # bang the controls around: full throttle / stop, full deflections
            p.set_actuators([float(rng.choice([0.0, 1.0]))] + list(rng.choice([-1.0, 1.0], 3)), k < 1500)
        p.step()
        if k % 20 == 0:
            tr, s = p.truth, p.sensors
            vals = tr.pos_ned_m + tr.vel_ned_m_s + tr.q_nb + tr.omega_b_rad_s + tr.accel_b_m_s2 + s.accel_b_m_s2
            assert all(math.isfinite(v) for v in vals), (name, k)
            assert abs(sum(q * q for q in tr.q_nb) - 1.0) < 1e-9
    for strip in ("htail", "vtail", "wing_outer_left", "fuselage"):
        assert math.isfinite(f[f"aero/strip/{strip}/fx-N"]) and math.isfinite(f[f"aero/strip/{strip}/fn-N"])


def test_held_in_a_hang_it_stays_put_and_its_accelerometer_reads_the_hold():
    # JSBSim's hold-down zeroes the accelerations (free fall, to an accelerometer); held in place the
    # accelerometer reads what holds it: +g along the nose pointing up. Let go, it moves (motor at 30 %: sinks)
    p = Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:30:0", sensor_noise=False))
    assert p.hanging and not p.held
    p.hold(True)
    p.set_actuators([0.3, 0.0, 0.0, 0.0], True)
    z0 = p.truth.pos_ned_m[2]
    for _ in range(500):
        p.step()
    t = p.truth
    assert p.held and t.pos_ned_m[2] == pytest.approx(z0, abs=1e-3) and max(map(abs, t.vel_ned_m_s)) < 1e-9
    g = p.fdm["accelerations/gravity-ft_sec2"] * 0.3048
    assert t.accel_b_m_s2 == pytest.approx((g, 0.0, 0.0), abs=1e-4)  # (pitch 90 deg - 1e-6 rad)
    assert p.pop_sensors().accel_b_m_s2 == pytest.approx((g, 0.0, 0.0), abs=1e-4)
    p.hold(False)
    for _ in range(500):
        p.step()
    assert not p.held and p.truth.vel_ned_m_s[2] > 0.5 and p.truth.accel_b_m_s2[0] < 0.9 * g
    p.reset()  # a restart lets go and reads the JSBSim accelerometer again
    assert not p.held
