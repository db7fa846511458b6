"""The software Pixhawk's own Hold and Land (the offboard-loss failsafe actions) on the real JSBSim
models, stepped in-process through the same HIL bridge: they hold, land and disarm, never NaN."""

from __future__ import annotations

import math

from plant.physics.model import Plant, PlantConfig
from plant.pixhawk.runner import build_software_pixhawk

HOME_ALT = 30.0


def _vehicle(airframe, initial, mode, params=None):
    cfg = PlantConfig(airframe=airframe, seed=4, initial=initial, home_alt_m=HOME_ALT)
    plant = Plant(cfg)
    loop = build_software_pixhawk(plant, cfg, mavlink_url=None, gcs_url=None, params=params, log=lambda s: None)
    assert loop.px.armed and loop.px.mode_name() == "HOLD"  # an air start is armed, in Hold
    loop.px.commander.select_mode(mode, loop.px.flight.now_us)
    return plant, loop


def _fly(plant, loop, seconds, until=None):
    track = []
    for k in range(int(seconds * 1000)):
        loop.step()
        if k % 100 == 0:
            tr = plant.truth
            assert all(math.isfinite(x) for x in tr.pos_ned_m + tr.q_nb)
            track.append(tr)
            if until is not None and until():
                break
    return track


def test_quadrotor_hold_keeps_position_and_altitude():
    plant, loop = _vehicle("quadrotor", "air:5:0", "HOLD")
    track = _fly(plant, loop, 10.0)
    for tr in track[20:]:
        assert abs(tr.alt_msl_m - HOME_ALT - 5.0) < 1.5
        assert math.hypot(tr.pos_ned_m[0], tr.pos_ned_m[1]) < 2.0
    assert loop.px.armed and not loop.px.flight.landed


def test_quadrotor_land_descends_at_the_land_speed_touches_down_and_disarms():
    plant, loop = _vehicle("quadrotor", "air:6:0", "LAND", params={"MPC_LAND_SPEED": 1.0})
    track = _fly(plant, loop, 20.0, until=lambda: not loop.px.armed)
    assert not loop.px.armed and loop.px.flight.landed
    descending = [tr.vel_ned_m_s[2] for tr in track if tr.alt_msl_m - HOME_ALT > 1.0][10:]
    assert 0.6 < sum(descending) / len(descending) < 1.4  # m/s down, about MPC_LAND_SPEED
    assert track[-1].on_ground
    assert plant.time_us < 15_000_000


def test_fixed_wing_hold_flies_level_and_land_glides_down_and_disarms():
    plant, loop = _vehicle("agile_fixed_wing", "air:50:9", "HOLD")
    track = _fly(plant, loop, 10.0)
    assert all(abs(tr.alt_msl_m - HOME_ALT - 50.0) < 6.0 for tr in track)
    assert track[-1].airspeed_m_s > 6.0
    plant, loop = _vehicle("agile_fixed_wing", "air:15:9", "LAND")
    track = _fly(plant, loop, 30.0, until=lambda: not loop.px.armed)
    assert track[-1].on_ground and track[-1].alt_msl_m - HOME_ALT < 1.0
    assert not loop.px.armed
