"""Sensors (plant/sensors/models.py), wind specs (plant/physics/wind.py) and plant geodesy (plant/geo.py)."""

from __future__ import annotations

import math

import pytest

from plant import geo
from plant.physics.model import Plant, PlantConfig
from plant.sensors.models import BARO_BITS, DIFF_PRESSURE_BIT, IMU_BITS, MAG_BITS
from plant.physics.wind import WindSpec, WindSpecError, parse_wind


def test_wind_spec_grammar():
    assert parse_wind("none") == WindSpec() == parse_wind("") == parse_wind(None)
    assert parse_wind("steady:3:-1:0.5").steady_ned_m_s == (3.0, -1.0, 0.5)
    t = parse_wind("turb:3")
    assert (t.turb_w20_m_s, t.turb_severity, t.turb_type) == (3.0, 3, 3) and t.has_turbulence
    assert parse_wind("turb:10").turb_severity == 4 and parse_wind("turb:20").turb_severity == 6
    assert parse_wind("turb:5:6:4").turb_severity == 6 and parse_wind("turb:5:6:4").turb_type == 4
    w = parse_wind(" Steady:3:0:0 + turb:6 + gust:2 ")
    assert w.steady_ned_m_s == (3.0, 0.0, 0.0) and w.turb_w20_m_s == 6.0 and w.gust_m_s == 2.0
    g = parse_wind("gust:2:5:1.5")
    assert (g.gust_m_s, g.gust_period_s, g.gust_duration_s) == (2.0, 5.0, 1.5)
    for bad in ("breeze", "steady:1:2", "steady:a:b:c", "turb:-1", "turb:3:9", "turb:3:3:5",
                "gust:2:0", "steady:1:1:1+steady:2:2:2", "turb:nan", "steady:1:1:1+"):
        with pytest.raises(WindSpecError):
            parse_wind(bad)


def test_geo_roundtrip_isa_and_field():
    f = geo.LocalFrame(45.5048, -73.5772, 30.0)
    lat, lon, alt = f.geodetic_from_ned(1000.0, -500.0, -20.0)
    assert f.ned_from_geodetic(lat, lon, alt) == pytest.approx((1000.0, -500.0, -20.0), abs=1e-6)
    assert (lat - 45.5048) * 111_132 == pytest.approx(1000.0, rel=0.01)   # ~111 km per degree
    assert geo.isa_pressure_pa(0.0) == 101325.0 and geo.isa_temperature_k(0.0) == 288.15
    assert geo.isa_pressure_pa(1000.0) == pytest.approx(89874.6, rel=1e-4)
    assert geo.pressure_altitude_m(geo.isa_pressure_pa(123.4)) == pytest.approx(123.4, abs=1e-6)
    n, e, d = geo.earth_field_ned_gauss(45.5, -73.6)
    assert math.degrees(math.atan2(e, n)) == pytest.approx(-14.0) and math.sqrt(n * n + e * e + d * d) == pytest.approx(0.535)
    for lat, lon in ((0.0, 0.0), (-35.0, 150.0), (60.0, 10.0)):   # dipole elsewhere: plausible magnitude
        assert 0.25 < math.sqrt(sum(c * c for c in geo.earth_field_ned_gauss(lat, lon))) < 0.65


def test_gps_fix_rate_units_delay_and_fields_updated_bits():
    p = Plant(PlantConfig(initial="air:20:0", sensor_noise=False, sets={"gps_delay_s": 0.05}))
    p.set_actuators([0.4163] * 4, True)
    fixes, bits = [], []
    for _ in range(1000):
        p.step()
        s = p.sensors
        bits.append(s.fields_updated)
        if s.gps is not None:
            fixes.append((p.time_us, s.gps))
    assert len(fixes) == 10                            # 10 Hz
    t, g = fixes[0]
    assert t == 50_000 and g.time_us == 50_000        # the sample of t = 0 arrives 50 ms later
    assert [b - a for (a, _), (b, _) in zip(fixes, fixes[1:])] == [100_000] * 9
    assert g.fix_type == 3 and g.satellites >= 6 and 0 < g.eph_cm < 500 and 0 < g.epv_cm < 500
    assert g.lat_e7 == round(45.5048e7) and g.lon_e7 == round(-73.5772e7)
    assert g.alt_mm == pytest.approx(50_000, abs=5)   # 20 m above the 30 m home, noise off
    assert abs(g.vel_n_cm_s) + abs(g.vel_e_cm_s) + abs(g.vel_d_cm_s) <= 1 and g.cog_cdeg == 65535
    assert all(b & IMU_BITS == IMU_BITS for b in bits)
    assert sum(1 for b in bits if b & MAG_BITS == MAG_BITS) == 50          # 50 Hz
    assert sum(1 for b in bits if b & BARO_BITS == BARO_BITS) == 50
    assert not any(b & DIFF_PRESSURE_BIT for b in bits)                     # quadrotor: no pitot


def test_pop_sensors_accumulates_updates_between_reads():
    p = Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:40:9"))
    p.set_actuators(p.trim.controls, True)
    n_gps, seen_mag = 0, 0
    for _ in range(250):        # read every 4th step only: nothing may be lost
        for _ in range(4):
            p.step()
        s = p.pop_sensors()
        n_gps += s.gps is not None
        seen_mag += bool(s.fields_updated & MAG_BITS)
        assert s.fields_updated & IMU_BITS == IMU_BITS
    assert n_gps == p.gps_count == 9 and seen_mag == 51   # fixes of 0..0.8 s (110 ms delay); mag 0..1 s at 50 Hz
    s = p.sensors
    assert s.diff_pressure_hpa == pytest.approx(0.5 * 1.2 * 9.0 ** 2 / 100.0 * math.cos(p.trim.alpha_rad) ** 2, rel=0.1)
    assert p.latest_gps is not None and abs(p.latest_gps.vel_n_cm_s - 900) < 60


def test_noise_statistics_and_knobs():
    p = Plant(PlantConfig(initial="air:20:0", seed=11, sets={"gyro_noise_density": 1e-3, "gyro_bias_sigma": 0.0,
                                                                "baro_noise_pa": 5.0, "mag_noise_density": 0.0}))
    p.set_actuators([0.4163] * 4, True)
    gz, baro, mag = [], [], []
    for _ in range(1000):
        p.step()
        s = p.sensors
        gz.append(s.gyro_b_rad_s[2])
        if s.fields_updated & BARO_BITS:
            baro.append(s.abs_pressure_hpa * 100.0)
        if s.fields_updated & MAG_BITS:
            mag.append(s.mag_b_gauss)
    sd = lambda x: math.sqrt(sum((v - sum(x) / len(x)) ** 2 for v in x) / (len(x) - 1))  # noqa: E731
    assert sd(gz) == pytest.approx(1e-3 * math.sqrt(1000.0), rel=0.1)
    assert sd(baro) == pytest.approx(5.0, rel=0.3)
    assert all(m == pytest.approx(geo.MONTREAL_FIELD, abs=1e-6) for m in mag)   # no noise; level, heading north
    with pytest.raises(ValueError):
        Plant(PlantConfig(sets={"gps_hz": 0.0}))


def test_imu_delay_and_mag_override():
    d = Plant(PlantConfig(initial="air:20:0", sensor_noise=False, sets={"imu_delay_s": 0.01, "mag_declination_deg": 0.0,
                                                                       "mag_inclination_deg": 0.0}))
    d.set_actuators([0.4163] * 4, True)     # hover, then full throttle: the specific force grows
    for _ in range(20):                     # while the motors spin up (slew-limited, ~60 ms)
        d.step()
    d.set_actuators([1.0] * 4, True)
    for _ in range(30):
        d.step()
    now = d.truth.accel_b_m_s2[2]
    delayed = d.sensors.accel_b_m_s2[2]
    assert delayed > now + 0.1               # the IMU reports the (smaller) thrust of 10 ms ago
    for _ in range(20):
        d.step()
    assert d.sensors.mag_b_gauss == pytest.approx((0.535, 0.0, 0.0), abs=1e-6)
