"""Mission files and reference generators (pure: no plant, no link)."""

import math
from pathlib import Path

import numpy as np
import pytest

from unicontrol_offboard import frames as fr
from unicontrol_offboard.control import State
from unicontrol_offboard.control.attitude import attitude_error
from unicontrol_offboard.missions.loader import MISSIONS_DIR, MissionError, load_mission
from unicontrol_offboard.missions.metrics import compute_metrics, roll_lag_s
from unicontrol_offboard.missions.segments import LineRef, SegmentContext

ALL = sorted(p.stem for p in MISSIONS_DIR.glob("*.toml"))


def test_required_missions_exist():
    for name in ("quad_hover", "quad_rolling_flip_case1", "quad_rolling_flip_case2", "fw_level_flight",
                 "fw_rolling_harrier", "fw_aggressive_turnaround"):
        assert name in ALL


@pytest.mark.parametrize("name", ALL)
def test_missions_load(name):
    m = load_mission(name)
    assert m.segments and m.criteria and any(s.maneuver for s in m.segments)


@pytest.mark.parametrize("name,airborne", [("quad_hover", False), ("quad_hover_wind", False),
                                           ("quad_rolling_flip_case1", True), ("fw_aggressive_turnaround", True)])
def test_which_missions_start_in_the_air(name, airborne):
    """`fly --connect` refuses an airborne-start mission on a grounded vehicle (runner/preflight.py)."""
    assert load_mission(name).starts_in_the_air is airborne


def flip_segment(name):
    m = load_mission(name)
    seg = next(s for s in m.segments if s.kind == "rolling_flip")
    seg.begin(SegmentContext(State(p_i=(1.0, 2.0, -15.0), q=fr.q_from_euler(0, 0, 0.4)), 0.0))
    return m, seg


@pytest.mark.parametrize("name,duration", [("quad_rolling_flip_case1", 0.88), ("quad_rolling_flip_case2", 0.75)])
def test_flip_profile(name, duration):
    m, seg = flip_segment(name)
    assert seg.duration == pytest.approx(duration, abs=0.06)
    ts = np.linspace(0, seg.duration, 2001)
    ang = np.array([seg.roll_profile(t)[0] for t in ts])
    rate = np.array([seg.roll_profile(t)[1] for t in ts])
    assert ang[-1] == pytest.approx(2 * math.pi) and ang[0] == 0.0
    assert np.all(np.diff(ang) >= -1e-12)  # monotone
    # the rate is the derivative of the angle
    assert np.allclose(np.gradient(ang, ts), rate, atol=seg.acc * (ts[1] - ts[0]) * 2)
    assert rate.max() == pytest.approx(seg.w_max)
    # reference: position and yaw held at the start values
    ref = seg.reference(0.3, State())
    assert ref.p_i == (1.0, 2.0, -15.0)
    assert fr.euler_from_q(ref.q)[2] == pytest.approx(0.4)
    if name.endswith("case2"):
        assert ref.position_control is False
        assert seg.reference(seg.duration + 0.01, State()).position_control is True


def test_case2_gains():
    m = load_mission("quad_rolling_flip_case2")
    assert m.gains["K_ap"] == [110.0, 110.0, 22.0] and m.gains["K_ad"] == [20.0, 20.0, 4.0]


def test_line_projection_and_harrier_reference():
    line = LineRef((0.0, 0.0, -30.0), math.radians(90.0))  # east
    p_ref, along, cross = line.project((1.0, 5.0, -29.0))
    assert along == pytest.approx(5.0) and cross == pytest.approx(-1.0)
    assert np.allclose(p_ref, (0.0, 5.0, -30.0))
    m = load_mission("fw_rolling_harrier")
    seg = next(s for s in m.segments if s.kind == "rolling_harrier")
    seg.begin(SegmentContext(State(p_i=(0.0, 0.0, -30.0), q=fr.q_from_euler(0, 0.1, 0.0)), 0.0))
    r = seg.reference(0.2, State(p_i=(2.0, 0.3, -30.2)))
    assert fr.euler_from_q(r.q)[0] == pytest.approx(1.0, abs=1e-6)  # 5 rad/s × 0.2 s
    assert r.omega_r == pytest.approx((5.0, 0.0, 0.0), rel=1e-5)
    v_i = fr.to_inertial(r.q, r.v_r)
    assert np.allclose(v_i, (9.0, 0.0, 0.0), atol=1e-9)
    assert not seg.done(0.2, State(p_i=(19.0, 0.0, -30.0)))
    assert seg.done(0.2, State(p_i=(20.5, 0.0, -30.0)))


def test_turnaround_switches_on_vehicle_state():
    m = load_mission("fw_aggressive_turnaround")
    seg = next(s for s in m.segments if s.kind == "turnaround")
    seg.begin(SegmentContext(State(p_i=(0.0, 0.0, -30.0), q=fr.q_from_euler(0, 0.1, 0.0)), math.pi / 2))
    r = seg.reference(0.05, State(q=fr.q_from_euler(0, math.radians(30), 0)))
    assert seg.phase == "pitch_up" and fr.euler_from_q(r.q)[1] == pytest.approx(math.pi / 2, abs=1e-6)
    r = seg.reference(0.2, State(q=fr.q_from_euler(0, math.radians(50), 0)))
    assert seg.phase == "inverted"
    roll, pitch, yaw = fr.euler_from_q(r.q)
    assert abs(roll) == pytest.approx(math.pi) and abs(fr.wrap_pi(yaw - math.pi)) < 1e-9
    r = seg.reference(0.5, State(q=fr.q_from_euler(math.pi, math.radians(9), math.pi)))
    # the mission rolls out the negative way, the roll reference leading the aircraft's by 120°: 180° - 120°
    assert seg.phase == "roll_out" and fr.euler_from_q(r.q)[0] == pytest.approx(math.radians(60), abs=1e-9)
    # still slow: the roll-out reference holds; flying again (|v| >= 0.75 x exit speed): an ordinary line
    # onto the reversed heading...
    r = seg.reference(0.6, State(q=fr.q_from_euler(0.3, 0.0, math.pi), v_b=(4.0, 0.0, 0.0)))
    assert seg.phase == "roll_out"
    r = seg.reference(0.7, State(q=fr.q_from_euler(0.3, 0.0, math.radians(175)), v_b=(7.0, 0.0, 0.0)))
    assert seg.phase == "level" and fr.euler_from_q(r.q)[0] == pytest.approx(0.0, abs=1e-9)
    assert abs(fr.wrap_pi(fr.euler_from_q(r.q)[2] - math.pi)) < 1e-9
    # ...and if the gusts have left the nose 50° short of it, a banked turn onto it (right: heading increases)
    r = seg.reference(0.8, State(q=fr.q_from_euler(0.0, 0.0, math.radians(130)), v_b=(8.0, 0.0, 0.0)))
    assert seg.phase == "level_capture" and fr.euler_from_q(r.q)[0] > math.radians(30)


def _roll_out_segment(direction: str):
    m = load_mission("fw_aggressive_turnaround")
    seg = next(s for s in m.segments if s.kind == "turnaround")
    seg.params = dict(seg.params, roll_out_direction=direction)
    seg.begin(SegmentContext(State(p_i=(0.0, 0.0, -30.0), q=fr.q_from_euler(0, 0.2, 0.0)), math.pi / 2))
    return seg


@pytest.mark.parametrize("direction, sign", [("negative", -1.0), ("positive", 1.0)])
def test_roll_out_rolls_the_chosen_way_from_either_side_of_inverted(direction, sign):
    """Inverted with the wings 5° either side of 180°, nose 40° up, heading 5° off: Eq. (13)'s error to the
    roll-out reference has its roll part in the chosen direction on both sides (the paper's step to level
    leaves it to the sign of those 5°), then the reference becomes level flight within 90° of level."""
    seg = _roll_out_segment(direction)
    for roll_deg in (175.0, -175.0):
        q = fr.q_from_euler(math.radians(roll_deg), math.radians(40), math.pi + math.radians(5))
        e = attitude_error(q, seg.roll_out_reference(q))
        assert sign * e[0] > 1.5  # rad: a big roll the chosen way, not a near-180° toss-up
    # past the halfway point the reference is level flight itself, and it never leads past level
    for roll_deg in (-sign * 80.0, -sign * 100.0):
        q = fr.q_from_euler(math.radians(roll_deg), 0.1, math.pi)
        assert seg.roll_out_reference(q) == pytest.approx(seg.q_level)
    ref = seg.roll_out_reference(fr.q_from_euler(math.radians(-sign * 150.0), 0.1, math.pi))
    assert fr.euler_from_q(ref)[0] == pytest.approx(math.radians(-sign * 30.0), abs=1e-9)  # 150° → 30°, 120° ahead
    # nose within 20° of vertical (a dive): no roll angle to lead, the reference is level flight
    assert seg.roll_out_reference(fr.q_from_euler(math.pi, math.radians(-75), math.pi)) == seg.q_level


def test_shortest_roll_out_is_the_papers_step_and_its_way_flips_at_inverted():
    seg = _roll_out_segment("shortest")
    signs = []
    for roll_deg in (175.0, -175.0):
        q = fr.q_from_euler(math.radians(roll_deg), math.radians(40), math.pi + math.radians(5))
        assert seg.roll_out_reference(q) == seg.q_level
        signs.append(math.copysign(1.0, attitude_error(q, seg.q_level)[0]))
    assert signs[0] == -signs[1]  # 10° of roll decide which way round the step to level goes


def test_roll_lag_by_cross_correlation():
    t = np.arange(0, 2.0, 0.005)
    ref = np.degrees(5.0 * t)
    for lag in (0.0, 0.03, 0.08):
        est = np.degrees(5.0 * np.clip(t - lag, 0, None)) + 2.0 * np.sin(9 * t)
        assert roll_lag_s(t, (est + 180) % 360 - 180, (ref + 180) % 360 - 180) == pytest.approx(lag, abs=0.011)


def test_metrics_on_a_synthetic_flight():
    t = np.arange(0, 6.0, 0.005)
    n = t.size
    man = (t >= 1.0) & (t < 2.0)
    p = np.zeros((n, 3))
    p[:, 2] = -15 + np.where(t > 1, np.minimum(3.0, (t - 1) * 3), 0)  # drops 3 m
    q_ref = np.tile([1.0, 0, 0, 0], (n, 1))
    q = np.array([fr.q_from_euler(0, math.radians(5.0) * (1 < ti < 2), 0) for ti in t])
    log = {"t": t, "p_i": p, "p_ref": np.tile([0, 0, -15.0], (n, 1)), "q": q, "q_ref": q_ref,
           "omega_b": np.zeros((n, 3)), "maneuver": man}
    m = compute_metrics(log, "hover")
    assert m["altitude_drop_m"] == pytest.approx(3.0)
    assert m["max_euler_error_deg"]["pitch"] == pytest.approx(5.0, abs=1e-6)
    assert m["settled_euler_error_deg"]["pitch"] == pytest.approx(0.0, abs=1e-9)
    assert m["final_position_error_m"] == pytest.approx(3.0)


def test_turnaround_metrics_on_a_synthetic_turnaround():
    """A kinematic turnaround with known answers: north at 8 m/s decelerating at 16 m/s² from the maneuver start
    (t = 0.5 s) — 2 m forward at most —, 0.3 m east and 0.8 m up at most; the nose pitches over at 300°/s
    (vertical at +0.3 s, inverted with the reversed heading at +0.6 s), then rolls 180° in 0.4 s to level."""
    t = np.arange(0.0, 3.0, 0.005)
    tau = np.clip(t - 0.5, 0.0, None)
    man = (t >= 0.5) & (t <= 2.5)
    fwd = np.where(tau < 0.5, 8.0 * tau - 8.0 * tau**2, 2.0 - 8.0 * np.minimum(tau - 0.5, 1.0) ** 2)
    p = np.stack([fwd, 0.3 * np.sin(np.pi * np.minimum(tau, 1.0) / 2.0) ** 2, -0.8 * np.sin(np.pi * np.minimum(tau, 0.5)) ** 2], axis=1)
    theta = np.radians(np.clip(300.0 * tau, 0.0, 180.0))
    phi = np.radians(np.clip(450.0 * (tau - 0.6), 0.0, 180.0))
    q = np.array([fr.qmul((math.cos(a / 2), 0.0, math.sin(a / 2), 0.0), (math.cos(b / 2), math.sin(b / 2), 0.0, 0.0))
                  for a, b in zip(theta, phi)])
    phase = np.where(tau < 0.15, "pitch_up", np.where(tau < 0.6, "inverted", np.where(tau < 1.0, "roll_out", "level")))
    log = {"t": t, "p_i": p, "p_ref": p, "q": q, "q_ref": q, "omega_b": np.zeros((t.size, 3)), "maneuver": man,
           "phase": list(phase)}
    m = compute_metrics(log, "turnaround")
    assert m["forward_travel_m"] == pytest.approx(2.0, abs=1e-3)
    assert m["lateral_travel_m"] == pytest.approx(0.3, abs=1e-3)
    assert m["altitude_change_m"] == pytest.approx(0.8, abs=1e-3) and m["altitude_gain_m"] == pytest.approx(0.8, abs=1e-3)
    assert m["heading_change_deg"] == pytest.approx(180.0, abs=1e-6)
    assert m["pitch_peak_deg"] == pytest.approx(90.0, abs=1.0) and m["pitch_peak_time_s"] == pytest.approx(0.3, abs=0.006)
    assert m["roll_out_start_s"] == pytest.approx(0.6, abs=0.006)
    # heading within 15° of reversed and wings within 30° of level from φ = 150°: 0.6 + 150/450 s
    assert m["turnaround_time_s"] == pytest.approx(0.6 + 150.0 / 450.0, abs=0.006)


def write(tmp_path, text):
    p = Path(tmp_path) / "m.toml"
    p.write_text(text)
    return p


BASE = (MISSIONS_DIR / "quad_rolling_flip_case1.toml").read_text()


@pytest.mark.parametrize("mutate,key", [
    (lambda s: s.replace('airframe = "quadrotor"', 'airframe = "blimp"'), "mission.airframe"),
    (lambda s: s.replace("max_rate_deg_s = 500.0", "max_rate_deg_s = \"fast\""), "segment[1].max_rate_deg_s"),
    (lambda s: s.replace("max_rate_deg_s = 500.0\n", ""), "segment[1].max_rate_deg_s"),
    (lambda s: s.replace('kind = "rolling_flip"', 'kind = "loop"'), "segment[1].kind"),
    (lambda s: s.replace("maneuver = true\n", "maneuver = true\nwobble = 1\n"), "segment[1].wobble"),
    (lambda s: s.replace("[sil]\n", "[sil]\ncolour = 1\n"), "sil.colour"),
    (lambda s: s.replace("min = 350.0", "least = 350.0"), "criterion[0]"),
    (lambda s: s.replace("[[segment]]", "[[segment]", 1), "<syntax>"),
    (lambda s: s.replace('kind = "rolling_flip"', 'kind = "rolling_flip"\ngains = { K_pd = -0.1 }'),
     "segment[1].gains.K_pd"),
    # values of the wrong shape are named too (they raised TypeError before)
    (lambda s: s.replace('kind = "rolling_flip"', 'kind = ["rolling_flip"]'), "segment[1].kind"),
    (lambda s: s.replace('kind = "rolling_flip"', 'kind = { a = 1 }'), "segment[1].kind"),
    (lambda s: "criterion = 3\n" + s.split("[[criterion]]")[0], "criterion"),
    (lambda s: 'criterion = "max"\n' + s.split("[[criterion]]")[0], "criterion"),
])
def test_bad_mission_names_file_and_key(tmp_path, mutate, key):
    p = write(tmp_path, mutate(BASE))
    with pytest.raises(MissionError) as ei:
        load_mission(p)
    assert ei.value.key == key and str(p) in str(ei.value)


TURN = (MISSIONS_DIR / "fw_aggressive_turnaround.toml").read_text()


@pytest.mark.parametrize("line, problem", [
    ('roll_out_direction = "left"', 'expected "shortest" or "positive" or "negative"'),
    ("roll_out_direction = -1", 'expected "shortest"'),
    ('roll_out_direction = ["positive"]', 'expected "shortest"'),
    ("roll_out_lead_deg = 180.0", "(0, 180)"),
    ("roll_out_lead_deg = 0", "(0, 180)"),
])
def test_bad_roll_out_option_names_its_key(tmp_path, line, problem):
    key = line.split(" =")[0]
    text = "\n".join(line if ln.startswith(key + " =") else ln for ln in TURN.splitlines())
    assert line in text
    with pytest.raises(MissionError) as ei:
        load_mission(write(tmp_path, text))
    assert ei.value.key == f"segment[1].{key}" and problem in ei.value.problem


@pytest.mark.parametrize("psi_deg", [0.0, 60.0, -120.0, 179.0])
def test_a_hover_begun_in_a_hang_keeps_the_hang(psi_deg):
    # a fixed-wing hanging on its propeller, pitched up from flight along psi: its belly faces psi. The hover
    # segment's reference is then that very attitude (no 180 deg roll about the thrust axis to start with)
    from unicontrol_offboard.missions.segments import Segment, heading_of
    q = fr.q_from_euler(0.0, math.radians(89.9), math.radians(psi_deg))
    assert math.degrees(heading_of(q, math.pi / 2)) == pytest.approx(psi_deg, abs=0.01)
    seg = Segment(kind="hover", name="hang", params={"duration_s": 1.0})
    seg.begin(SegmentContext(State(q=q), math.pi / 2))
    ref = seg.reference(0.0, State(q=q))
    assert math.degrees(fr.rotation_angle(fr.qmul(fr.qconj(q), ref.q))) < 0.2
    # a quadrotor's heading is its nose's, level or not
    q_quad = fr.q_from_euler(0.0, 0.0, math.radians(psi_deg))
    assert math.degrees(heading_of(q_quad, 0.0)) == pytest.approx(psi_deg, abs=0.01)


def test_attitude_error_metric_is_the_rotation_angle_at_any_attitude():
    # a hanging fixed-wing (nose vertical, where Euler roll and yaw are degenerate): the reference hangs with its
    # belly north; the aircraft turns 12 deg about its thrust axis for a second and tilts 5 deg for another, and
    # its quaternion flips sign at random (the same attitude): the metric is the rotation angle, 12 deg
    n = 400
    t = np.linspace(0.0, 4.0, n)
    q_ref = np.tile(fr.q_from_euler(0.0, math.radians(90.0), 0.0), (n, 1))
    rng = np.random.default_rng(3)
    q = []
    for ti, qr in zip(t, q_ref):
        d = fr.q_from_euler(math.radians(12.0) * (1 < ti < 2), math.radians(5.0) * (2.5 < ti < 3.5), 0.0)
        qq = np.array(fr.qmul(qr, d))
        q.append(qq if rng.random() < 0.5 else -qq)
    log = {"t": t, "p_i": np.zeros((n, 3)), "p_ref": np.zeros((n, 3)), "q": np.array(q), "q_ref": q_ref,
           "omega_b": np.zeros((n, 3)), "maneuver": np.ones(n, bool)}
    m = compute_metrics(log, "hover")
    assert m["max_attitude_error_deg"] == pytest.approx(12.0, abs=0.01)


def test_tilt_error_metric_ignores_the_twist_about_the_thrust_axis():
    # the same hanging fixed-wing: a 12 deg twist about its thrust axis (body x) is no tilt; a 5 deg pitch is
    n = 400
    t = np.linspace(0.0, 4.0, n)
    q_ref = np.tile(fr.q_from_euler(0.0, math.radians(90.0), 0.0), (n, 1))
    q = np.array([fr.qmul(qr, fr.q_from_euler(math.radians(12.0) * (1 < ti < 2), math.radians(5.0) * (2.5 < ti < 3.5),
                                              0.0)) for ti, qr in zip(t, q_ref)])
    log = {"t": t, "p_i": np.zeros((n, 3)), "p_ref": np.zeros((n, 3)), "q": q, "q_ref": q_ref,
           "omega_b": np.zeros((n, 3)), "maneuver": np.ones(n, bool)}
    m = compute_metrics(log, "hover", force_axis_b=(1.0, 0.0, 0.0))
    assert m["max_tilt_error_deg"] == pytest.approx(5.0, abs=0.01)
    assert m["max_attitude_error_deg"] == pytest.approx(12.0, abs=0.01)
    # a quadrotor's thrust axis is -z: a pure yaw is no tilt either
    log["q_ref"] = np.tile((1.0, 0.0, 0.0, 0.0), (n, 1))
    log["q"] = np.array([fr.q_from_euler(0.0, 0.0, math.radians(30.0) * (ti > 2)) for ti in t])
    quad = compute_metrics(log, "hover", force_axis_b=(0.0, 0.0, -1.0))
    assert quad["max_tilt_error_deg"] == pytest.approx(0.0, abs=1e-6)
    assert "max_tilt_error_deg" not in compute_metrics(log, "hover")


def test_a_hover_after_a_holding_segment_keeps_its_heading_and_position():
    # hover "settle" then hover "hang": the aircraft has twisted 6 deg about its thrust axis meanwhile; the second
    # hover keeps the first's heading (and hold point), as the reference it was holding — no ratchet
    from unicontrol_offboard.missions.segments import Segment
    q0 = fr.q_from_euler(0.0, math.radians(89.9), 0.0)
    first = Segment(kind="hover", name="settle", params={"duration_s": 1.0})
    first.begin(SegmentContext(State(p_i=(1.0, 2.0, -30.0), q=q0), math.pi / 2))
    twisted = fr.qmul(q0, fr.q_from_euler(math.radians(6.0), 0.0, 0.0))
    second = Segment(kind="hover", name="hang", params={"duration_s": 1.0})
    second.begin(first.context_after(State(p_i=(1.3, 2.1, -30.2), q=twisted)))
    ref = second.reference(0.0, State(q=twisted))
    assert math.degrees(fr.rotation_angle(fr.qmul(fr.qconj(first.q_hover), ref.q))) < 1e-6
    assert ref.p_i == (1.0, 2.0, -30.0)
    # without a holding segment before it, a hover takes the heading it finds
    alone = Segment(kind="hover", name="hang", params={"duration_s": 1.0})
    alone.begin(SegmentContext(State(q=twisted), math.pi / 2))
    assert math.degrees(fr.rotation_angle(fr.qmul(fr.qconj(twisted), alone.reference(0.0, State(q=twisted)).q))) < 0.2
