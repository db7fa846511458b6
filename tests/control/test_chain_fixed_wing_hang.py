"""Controller → allocation → the JSBSim agile fixed-wing (the plant's own model, in process): the paper's
controller holds a prop-hang. Sect. 3.4 analyses the agile fixed-wing in its hover reference orientation
(nose up, thrust axis vertical); here that orientation is flown from a hang at rest, on the true state at
200 Hz (no estimator, no sensor noise, no MAVLink: the chain's physics only), with the gains of
``missions/fw_hover.toml`` (Table 3's attitude gains, more velocity feedback in the position loop). The attitude
is checked as the angle of the nose from the vertical — Euler roll and yaw are degenerate at 90° pitch — and
the hold point as a distance. With Table 3's position gains the hang oscillates sideways and leaves within
20 s, and with no feedback at all it falls off: both are checked too, so the first test measures the feedback
and the mission's gains, not the trim."""

import math

from plant.physics.model import Plant, PlantConfig
from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.control import Reference, State, UnifiedController
from unicontrol_offboard.missions.loader import load_mission

DT = 0.005  # the control period; the plant steps at 1 kHz


def _nose_from_vertical_deg(q) -> float:
    nose = fr.to_inertial(q, (1.0, 0.0, 0.0))
    return math.degrees(math.acos(max(-1.0, min(1.0, -nose[2]))))


def _fly_hang(duration_s: float, gains: dict | None = None, controlled: bool = True):
    af = load_airframe("agile_fixed_wing")
    plant = Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:30:0", sensor_noise=False))
    assert plant.trim is None and plant.hanging  # below the trim speed: the plant starts hanging on its propeller
    g = af.gains.with_values(**(load_mission("fw_hover").gains if gains is None else gains))
    ctl, alloc = UnifiedController(af, gains=g), make_allocator(af)
    hold = plant.truth.pos_ned_m
    ref = Reference(p_i=hold, q=fr.q_from_euler(0.0, math.pi / 2, 0.0))  # belly north, as the plant hangs
    first_u = None
    worst_pos, worst_nose = 0.0, 0.0
    for _ in range(int(round(duration_s / DT))):
        tr = plant.truth
        st = State(tr.pos_ned_m, fr.to_body(tr.q_nb, tr.vel_ned_m_s), tr.q_nb, tr.omega_b_rad_s, tr.time_us * 1e-6)
        if controlled or first_u is None:
            out = ctl.update(st, ref, DT)
            u = alloc.allocate(out.f_c, out.m_c, st.v_b, DT).normalized
            first_u = first_u or list(u)
        plant.set_actuators(u if controlled else first_u, True)
        for _ in range(5):
            plant.step()
        worst_pos = max(worst_pos, math.dist(plant.truth.pos_ned_m, hold))
        worst_nose = max(worst_nose, _nose_from_vertical_deg(plant.truth.q_nb))
    plant.close()
    return worst_pos, worst_nose


def test_the_controller_holds_the_fixed_wing_in_a_prop_hang():
    worst_pos, worst_nose = _fly_hang(30.0)
    assert worst_pos < 0.5, f"drifted {worst_pos:.2f} m from the hold point"
    assert worst_nose < 12.0, f"nose {worst_nose:.1f}° from the vertical"


def test_table_3_position_gains_let_the_hang_swing_away():
    # K_pp 0.08, K_pd 0.1: the sideways swing grows (the mission file says why) and the aircraft leaves the hang
    worst_pos, worst_nose = _fly_hang(20.0, gains={})
    assert worst_pos > 5.0 and worst_nose > 45.0, (worst_pos, worst_nose)


def test_without_feedback_the_hang_falls_off():
    # the controller's first output held open loop: the propeller torque and the slipstream's small errors are
    # left uncorrected, and the aircraft leaves the hang (so the tests above measure the feedback)
    worst_pos, worst_nose = _fly_hang(10.0, controlled=False)
    assert worst_pos > 2.0 or worst_nose > 30.0, (worst_pos, worst_nose)
