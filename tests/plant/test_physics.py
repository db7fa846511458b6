"""The JSBSim plant (plant/physics/model.py) with real jsbsim: rest, hover, take-off, time, actuators,
reproducibility, knobs. The fixed-wing flight cases are in test_physics_fixed_wing.py."""

from __future__ import annotations

import math

import pytest

from plant import geo
from plant.physics.params import PlantConfigError
from plant.physics.model import Plant, PlantConfig

G = 9.80665
KT, MASS, IDLE, MAX = 6.91e-8, 1.02, 3000.0, 10244.5   # Table 1/2 and the model's speed range
HOVER_RPM = math.sqrt(MASS * G / (4 * KT))              # 6015.8 rpm
U_HOVER = (HOVER_RPM - IDLE) / (MAX - IDLE)             # 0.4163


def run(plant, n, controls=None, armed=True):
    if controls is not None:
        plant.set_actuators(controls, armed)
    for _ in range(n):
        plant.step()


@pytest.mark.parametrize("airframe", ["quadrotor", "agile_fixed_wing"])
def test_at_rest_on_ground_specific_force_baro_mag(airframe):
    exact = Plant(PlantConfig(airframe=airframe, sensor_noise=False))
    s, tr = exact.sensors, exact.truth
    assert tr.on_ground
    if airframe == "quadrotor":   # level on its feet: (0, 0, -g); the fixed-wing sits 7.65 deg nose-up
        assert s.accel_b_m_s2 == pytest.approx((0.0, 0.0, -G), abs=5e-3)
    else:
        th = math.radians(7.65)
        assert s.accel_b_m_s2 == pytest.approx((G * math.sin(th), 0.0, -G * math.cos(th)), abs=0.02)
    assert math.sqrt(sum(a * a for a in s.accel_b_m_s2)) == pytest.approx(G, abs=5e-3)
    assert max(abs(w) for w in s.gyro_b_rad_s) < 1e-3
    # barometer: ISA at the vehicle altitude, and the same as JSBSim's own standard atmosphere
    assert s.abs_pressure_hpa == pytest.approx(geo.isa_pressure_pa(tr.alt_msl_m) / 100.0, abs=1e-6)
    assert s.abs_pressure_hpa == pytest.approx(exact.fdm["atmosphere/P-psf"] * 47.880259 / 100.0, abs=0.05)
    assert s.abs_pressure_hpa == pytest.approx(1009.6, abs=0.3)          # ISA at ~30 m MSL
    assert s.temperature_c == pytest.approx(15.0 - 0.0065 * 30.0, abs=0.05)
    assert s.pressure_alt_m == pytest.approx(tr.alt_msl_m, abs=0.01)
    assert tr.alt_msl_m == pytest.approx(30.0, abs=0.3)
    assert 0.25 < math.sqrt(sum(m * m for m in s.mag_b_gauss)) < 0.65
    noisy = Plant(PlantConfig(airframe=airframe, seed=3))
    acc = []
    for _ in range(400):
        noisy.step()
        acc.append(noisy.sensors.accel_b_m_s2)
    mean = [sum(a[i] for a in acc) / len(acc) for i in range(3)]
    ref = s.accel_b_m_s2
    assert all(abs(mean[i] - ref[i]) < 0.8 for i in range(3))            # turn-on bias sigma 0.196
    sd = math.sqrt(sum((a[2] - mean[2]) ** 2 for a in acc) / (len(acc) - 1))
    assert sd == pytest.approx(1.86e-3 * math.sqrt(1000.0), rel=0.25)    # [IRIS] density at 1 kHz


def test_time_advances_by_dt_per_step():
    p = Plant(PlantConfig(physics_hz=1000.0))
    assert p.time_us == 0 and p.sensors.time_us == 0
    for k in range(1, 6):
        p.step()
        assert p.time_us == 1000 * k
        assert p.sensors.time_us == p.time_us and p.truth.time_us == p.time_us
    p2 = Plant(PlantConfig(physics_hz=400.0))
    p2.step()
    assert p2.time_us == 2500


def test_quadrotor_hovers_at_table1_hover_speed():
    p = Plant(PlantConfig(initial="air:20:0", sensor_noise=False))
    h0 = -p.truth.pos_ned_m[2]
    run(p, 3000, [U_HOVER] * 4)
    tr = p.truth
    # T = k_t rpm^2 = m g0 exactly; JSBSim's WGS-84 gravity at 45.5 N is ~9.8062, 0.0005 m/s^2
    # less than g0, so the vehicle rises a few millimetres in 3 s: that is the whole drift.
    assert -tr.pos_ned_m[2] - h0 == pytest.approx(0.0, abs=0.02)
    assert abs(tr.vel_ned_m_s[2]) < 0.01
    assert abs(tr.q_nb[1]) < 1e-3 and abs(tr.q_nb[2]) < 1e-3 and max(map(abs, tr.omega_b_rad_s)) < 1e-3
    rpm = p.actuator_state()
    assert rpm["propulsion/rotor[0]/rpm"] == pytest.approx(HOVER_RPM, rel=1e-6)
    assert not tr.on_ground


def test_quadrotor_stays_on_ground_when_stopped_and_takes_off_at_high_throttle():
    p = Plant(PlantConfig(sensor_noise=False))
    z0 = p.truth.pos_ned_m[2]
    run(p, 2000, [0.0] * 4, armed=False)
    assert p.truth.on_ground and abs(p.truth.pos_ned_m[2] - z0) < 0.005
    run(p, 2000, [1.0] * 4, armed=False)         # disarmed: commands ignored
    assert p.truth.on_ground
    assert max(p.actuator_state().values()) == 0.0
    run(p, 1500, [0.9] * 4, armed=True)
    assert not p.truth.on_ground and -p.truth.pos_ned_m[2] > 1.0


def test_yaw_torque_signs_follow_eq66():
    p = Plant(PlantConfig(initial="air:20:0", sensor_noise=False))
    # motors 1,2 faster than 3,4: net reaction torque +z (Eq. 66) -> positive yaw acceleration
    run(p, 200, [U_HOVER + 0.05, U_HOVER + 0.05, U_HOVER - 0.05, U_HOVER - 0.05])
    assert p.truth.omega_b_rad_s[2] > 0.05
    p = Plant(PlantConfig(initial="air:20:0", sensor_noise=False))
    run(p, 200, [U_HOVER + 0.05, U_HOVER - 0.05, U_HOVER - 0.05, U_HOVER + 0.05])  # right side up
    assert p.truth.omega_b_rad_s[0] < -0.05   # motors 1 (front-right), 4 (rear-right) faster: roll left


def test_bad_actuator_values_are_clamped_and_counted():
    p = Plant(PlantConfig(initial="air:20:0", sensor_noise=False))
    p.set_actuators([float("nan"), 2.0, -0.5, U_HOVER], True)
    assert p.bad_actuator_values == 3
    p.set_actuators(["x", float("inf"), 0.5, 0.5], True)
    assert p.bad_actuator_values == 5
    run(p, 500, [U_HOVER] * 4)
    assert all(math.isfinite(v) for v in p.truth.pos_ned_m)
    fw = Plant(PlantConfig(airframe="agile_fixed_wing", sensor_noise=False))
    fw.set_actuators([0.5, -1.5, 0.3, 1.0], armed=False)
    assert fw.bad_actuator_values == 1
    run(fw, 300)
    st = fw.actuator_state()
    assert st["propulsion/prop/rpm"] == 0.0 and st["fcs/elevator-pos-deg"] == 0.0  # disarmed


def test_output_names_come_from_the_model():
    assert Plant(PlantConfig()).output_names == ("Motor1", "Motor2", "Motor3", "Motor4")
    assert Plant(PlantConfig(airframe="agile_fixed_wing")).output_names == ("Motor1", "Servo1", "Servo2", "Servo3")


def _trace(cfg, n=1500, every=50):
    p = Plant(cfg)
    p.set_actuators([U_HOVER] * 4, True)
    out = []
    for k in range(n):
        p.step()
        if k % every == 0:
            s, t = p.sensors, p.truth
            out.append((s.accel_b_m_s2, s.gyro_b_rad_s, s.mag_b_gauss, s.abs_pressure_hpa, t.pos_ned_m, s.gps))
    return out


def test_same_seed_same_run_different_seed_differs():
    cfg = PlantConfig(initial="air:30:0", seed=7, wind="steady:1:2:0+turb:5+gust:2:1:0.6")
    a, b = _trace(cfg), _trace(cfg)
    assert a == b
    c = _trace(PlantConfig(initial="air:30:0", seed=8, wind="steady:1:2:0+turb:5+gust:2:1:0.6"))
    assert c != a
    assert [x[4] for x in c] != [x[4] for x in a]   # the turbulence, not only the sensor noise


def test_reset_replays_the_same_run():
    p = Plant(PlantConfig(initial="air:30:0", seed=2, wind="turb:4"))
    p.set_actuators([U_HOVER] * 4, True)
    run(p, 700)
    first = (p.truth, p.sensors)
    p.reset()
    assert p.time_us == 0
    p.set_actuators([U_HOVER] * 4, True)
    run(p, 700)
    assert (p.truth, p.sensors) == first


def test_turbulence_and_gusts_perturb_steady_wind_gives_airspeed():
    calm = Plant(PlantConfig(initial="air:30:0", sensor_noise=False))
    # JSBSim's Dryden filters run on the vehicle's airspeed (frozen turbulence): a vehicle hovering
    # in still air sees almost none, so the hovering case gets its mean wind too
    turb = Plant(PlantConfig(initial="air:30:0", sensor_noise=False, wind="steady:0:4:0+turb:6"))
    gust = Plant(PlantConfig(initial="air:30:0", sensor_noise=False, wind="gust:3:0.5:0.6"))
    wind = Plant(PlantConfig(initial="air:30:0", sensor_noise=False, wind="steady:3:0:0"))
    tn, gmax = [], 0.0
    for p in (calm, turb, gust, wind):
        p.set_actuators([U_HOVER] * 4, True)
    for k in range(2000):
        for p in (calm, turb, gust, wind):
            p.step()
        if k == 0:
            assert wind.truth.airspeed_m_s == pytest.approx(3.0, abs=0.01)
        tn.append(turb.fdm["atmosphere/turb-north-fps"])
        gmax = max(gmax, abs(gust.fdm["atmosphere/total-wind-north-fps"]) + abs(gust.fdm["atmosphere/total-wind-east-fps"]))
    assert calm.fdm["atmosphere/turb-north-fps"] == 0.0 and calm.truth.airspeed_m_s < 1e-3
    assert turb.fdm["atmosphere/turbulence/milspec/severity"] == 3   # W20 6 m/s = 19.7 fps -> "light"
    assert max(tn) - min(tn) > 0.5 and turb.truth.airspeed_m_s > 0.05
    assert gust.gusts_fired >= 1 and gmax > 1.0
    assert wind.fdm["atmosphere/total-wind-north-fps"] == pytest.approx(3 / 0.3048)
    assert wind.truth.vel_ned_m_s[0] > 0.5          # rotor and body drag carry it downwind


def test_mismatch_knobs_change_the_model():
    nominal = Plant(PlantConfig(initial="air:30:0", sensor_noise=False))
    weak = Plant(PlantConfig(initial="air:30:0", sensor_noise=False, sets={"thrust_scale": 0.9}))
    heavy = Plant(PlantConfig(initial="air:30:0", sensor_noise=False,
                              sets={"mass_kg": 1.1, "inertia_scale": 1.2, "motor_tau_s": 0.06}))
    assert heavy.fdm["inertia/mass-slugs"] * 14.5939 == pytest.approx(1.1, rel=1e-4)
    assert heavy.fdm["inertia/ixx-slugs_ft2"] == pytest.approx(1.2 * nominal.fdm["inertia/ixx-slugs_ft2"], rel=1e-6)
    assert heavy.fdm["params/motor-tau-s"] == 0.06
    for p in (nominal, weak, heavy):
        run(p, 1000, [U_HOVER] * 4)
    assert abs(nominal.truth.vel_ned_m_s[2]) < 0.01
    assert weak.truth.vel_ned_m_s[2] > 0.5 and heavy.truth.vel_ned_m_s[2] > 0.5   # both sink
    cg = Plant(PlantConfig(initial="air:30:0", sensor_noise=False, sets={"cg_x_m": 0.02}))
    run(cg, 300, [U_HOVER] * 4)
    assert cg.truth.omega_b_rad_s[1] < -0.05   # CG forward: the rotors pitch it nose-down
    with pytest.raises(PlantConfigError, match="unknown plant knob"):
        Plant(PlantConfig(sets={"thrust_scael": 1.0}))
    with pytest.raises(PlantConfigError, match="does not apply"):
        Plant(PlantConfig(sets={"servo_tau_s": 0.02}))
    with pytest.raises(PlantConfigError, match="out of range"):
        Plant(PlantConfig(sets={"mass_kg": -1}))


def test_bad_configuration_is_a_typed_error():
    with pytest.raises(PlantConfigError):
        Plant(PlantConfig(airframe="blimp"))
    with pytest.raises(PlantConfigError):
        Plant(PlantConfig(initial="air:-3:0"))
    with pytest.raises(ValueError, match="wind"):
        Plant(PlantConfig(wind="hurricane:9"))
