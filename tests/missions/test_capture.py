"""Line capture by a coordinated turn (missions/capture.py): signs against the FRD/NED geometry, the leash,
the hysteresis, and which segments use it."""

from __future__ import annotations

import math

import pytest

from unicontrol_offboard import frames as fr
from unicontrol_offboard.control.types import State
from unicontrol_offboard.missions.capture import G, TurnCapture
from unicontrol_offboard.missions.segments import LineRef, Segment, SegmentContext


def test_turn_right_banks_right_and_the_reference_heading_advances_at_the_turn_rate():
    c = TurnCapture()
    # flying north, the line runs east through the aircraft: turn right (heading increases in NED)
    out = c.update(0.0, math.radians(90.0), 0.0, 0.0, 10.0)
    assert c.active and out is not None
    bank, psi, rate = out
    assert bank == pytest.approx(math.radians(45.0))  # k_φ Δψ = 90° clamped to 45°: right wing down (+roll, FRD)
    assert rate == pytest.approx(G * math.tan(bank) / 10.0) and rate > 0.0
    assert psi == pytest.approx(0.0)  # first call: no time has passed
    bank, psi, rate = c.update(0.1, math.radians(90.0), 0.0, 0.0, 10.0)
    assert psi == pytest.approx(rate * 0.1)  # ψ_ref advanced by ψ̇ dt


def test_turn_left_is_the_mirror_image():
    c = TurnCapture()
    bank, _, rate = c.update(0.0, math.radians(-60.0), 0.0, 0.0, 8.0)
    assert bank == pytest.approx(-math.radians(45.0)) and rate < 0.0


def test_reference_heading_is_leashed_to_the_aircraft():
    c = TurnCapture()
    c.update(0.0, math.pi / 2, 0.0, 0.0, 10.0)
    for k in range(1, 200):  # the aircraft does not turn at all: ψ_ref may not run away from it
        _, psi, _ = c.update(0.01 * k, math.pi / 2, 0.0, 0.0, 10.0)
    assert psi == pytest.approx(c.lead_max_rad)


def test_intercept_course_points_back_at_the_line():
    c = TurnCapture()
    line_heading = 0.0  # north; cross-track > 0 is east of it (LineRef.project)
    assert LineRef((0.0, 0.0, 0.0), line_heading).project((0.0, 5.0, 0.0))[2] == pytest.approx(5.0)
    assert c.course(line_heading, 5.0) < 0.0  # east of the line: steer west of north
    assert c.course(line_heading, -5.0) > 0.0
    assert c.course(line_heading, 1e6) == pytest.approx(-c.intercept_max_rad)


def test_hysteresis_small_errors_never_capture_and_capture_ends_on_the_line():
    c = TurnCapture()
    assert c.update(0.0, math.radians(10.0), 1.0, 0.0, 9.0) is None  # 10° off, 1 m: ordinary line tracking
    assert c.update(0.1, 0.0, 4.0, 0.0, 9.0) is not None  # 4 m off the line: capture
    assert c.update(0.2, 0.0, 2.0, 0.0, 9.0) is not None  # still 2 m off: keeps capturing
    assert c.update(0.3, 0.0, 0.5, math.radians(3.0), 9.0) is None  # on the line and its heading: done


def _line(hover_pitch: float, **params) -> Segment:
    seg = Segment(kind=params.pop("kind", "line"), name="l", params={"speed_m_s": 9.0, **params})
    seg.begin(SegmentContext(State(p_i=(0.0, 0.0, -30.0), q=fr.q_from_euler(0.0, 0.2, 0.0)), hover_pitch))
    return seg


def test_fixed_wing_line_far_off_heading_references_a_banked_coordinated_turn():
    seg = _line(math.pi / 2, heading_deg=90.0, pitch_deg=10.0)
    st = State(p_i=(0.0, 0.0, -30.0), q=fr.q_from_euler(0.0, 0.2, 0.0))
    r = seg.reference(0.0, st)
    roll, pitch, yaw = fr.euler_from_q(r.q)
    assert seg.phase == "capture" and roll > math.radians(30.0) and abs(yaw) < 1e-9
    assert pitch == pytest.approx(math.radians(10.0))
    assert r.p_i[:2] == st.p_i[:2] and r.p_i[2] == pytest.approx(-30.0)  # only the line's altitude
    w_i = fr.to_inertial(r.q, r.omega_r)  # ω_ref: the turn rate about the inertial down axis
    assert w_i[0] == pytest.approx(0.0, abs=1e-12) and w_i[1] == pytest.approx(0.0, abs=1e-12) and w_i[2] > 0.0


@pytest.mark.parametrize("hover_pitch,kind,extra", [(0.0, "line", {}),  # a quadrotor flies any direction
                                                     (math.pi / 2, "rolling_harrier", {"roll_rate_deg_s": 286.5,
                                                                                       "distance_m": 20.0}),
                                                     (math.pi / 2, "line", {"turn_bank_deg": 0.0})])
def test_no_capture_where_it_does_not_belong(hover_pitch, kind, extra):
    seg = _line(hover_pitch, kind=kind, heading_deg=90.0, **extra)
    seg.reference(0.0, State(p_i=(0.0, 0.0, -30.0), q=fr.q_from_euler(0.0, 0.2, 0.0)))
    assert seg.capture is None and seg.phase == kind
