"""The pure control step (runner/step.py), without sockets: a whole mission flown in a closed loop against the
JSBSim plant stepped in process (true state, no estimator, no MAVLink), the outputs at a known equilibrium, the
segment hand-over at known times, repeated and reordered timestamps, and every non-finite path ending in the
safe output."""

from __future__ import annotations

import math

import pytest

from plant.physics.model import Plant, PlantConfig
from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.control import State
from unicontrol_offboard.frames import GRAVITY_M_S2
from unicontrol_offboard.missions.loader import load_mission
from unicontrol_offboard.runner.step import Command, ControlStep, MissionDone, NonFinite, Stale

from .helpers import write_mission

DT = 0.005  # 200 Hz, the missions' control rate; the plant steps at 1 kHz


def truth_state(plant: Plant) -> State:
    tr = plant.truth
    return State(tr.pos_ned_m, fr.to_body(tr.q_nb, tr.vel_ned_m_s), tr.q_nb, tr.omega_b_rad_s, tr.time_us * 1e-6)


def test_a_rolling_flip_mission_flown_against_the_jsbsim_plant_in_process():
    mission, airframe = load_mission("quad_rolling_flip_case1"), load_airframe("quadrotor")
    step = ControlStep(mission, airframe)
    plant = Plant(PlantConfig(airframe="quadrotor", initial="air:15:0", sensor_noise=False))
    assert [n.lower() for n in plant.output_names] == list(airframe.outputs)  # the same output order
    records, started = [], []
    try:
        for _ in range(int(20.0 / DT)):
            state = truth_state(plant)
            outcome = step.update(state.time_s, state)
            started += outcome.started
            if isinstance(outcome, MissionDone):
                break
            assert isinstance(outcome, Command), outcome
            assert outcome.signals == outcome.record.allocation.normalized
            assert all(0.0 <= u <= 1.0 for u in outcome.signals)
            records.append(outcome.record)
            plant.set_actuators(outcome.signals, True)
            for _ in range(5):
                plant.step()
        final = plant.truth
    finally:
        plant.close()
    assert isinstance(outcome, MissionDone)
    flip = step.sequence.segments[1]
    assert [(s.index, s.name) for s in started] == [(0, "hover"), (1, "flip"), (2, "recover")]
    # each segment hands over at the first state at or after its end (hover 2 s, the flip's profile, hover 8 s)
    for begun, end in ((started[1].t_s, 2.0), (started[2].t_s, started[1].t_s + flip.duration),
                       (outcome.t_s, started[2].t_s + 8.0)):
        assert end - 1e-9 <= begun < end + DT, (begun, end)
    assert [r.segment for r in records] == sorted(r.segment for r in records)
    assert {(r.segment, r.phase) for r in records} == {(0, "hover"), (1, "flip"), (2, "hover")}
    assert all(r.maneuver == (r.segment == 1) for r in records)
    assert all(b.t_s - a.t_s == pytest.approx(DT) and b.dt_s == pytest.approx(DT) for a, b in zip(records, records[1:]))
    rolled = math.degrees(sum(r.state.omega_b[0] * r.dt_s for r in records if r.segment == 1))
    assert rolled > 340.0, rolled  # a full roll about the body x axis
    roll, pitch, _ = fr.euler_from_q(final.q_nb)
    assert abs(math.degrees(roll)) < 3.0 and abs(math.degrees(pitch)) < 3.0  # back to level
    assert math.dist(final.pos_ned_m, records[-1].reference.p_i) < 0.5  # and at the held position


def hover_mission(tmp_path, *durations, gains: dict | None = None):
    """Hover segments of the given durations, the first the maneuver window; ``gains``: segment index → table."""
    text = ['[mission]\nname = "t_seq"\nairframe = "quadrotor"\ncontrol_rate_hz = 200.0\n']
    for i, d in enumerate(durations):
        text.append(f'[[segment]]\nkind = "hover"\nname = "h{i}"\nduration_s = {d}\nmaneuver = {str(i == 0).lower()}\n'
                    f'position_m = [0.0, 0.0, -10.0]\n')
        if gains and i in gains:
            text.append(f"gains = {{ {', '.join(f'{k} = {v}' for k, v in gains[i].items())} }}\n")
    path = tmp_path / "seq.toml"
    path.write_text("\n".join(text), encoding="utf-8")
    return load_mission(path)


AT_REST = State(p_i=(0.0, 0.0, -10.0), time_s=0.0)  # level, at the hold point, not moving


def at(t: float, state: State = AT_REST) -> State:
    return State(state.p_i, state.v_b, state.q, state.omega_b, t)


def test_at_rest_on_the_reference_the_step_asks_for_the_weight_and_no_moment(tmp_path):
    airframe = load_airframe("quadrotor")
    outcome = ControlStep(hover_mission(tmp_path, 1.0), airframe).update(0.0, AT_REST)
    rec = outcome.record
    assert rec.control.theta == (0.0, 0.0, 0.0) and rec.control.e_b == (0.0, 0.0, 0.0)  # Eqs. (6), (13)
    assert rec.control.q_ref_aug == pytest.approx(rec.reference.q)  # Eq. (8) with Θ = 0
    assert rec.control.f_c == pytest.approx(airframe.mass_kg * GRAVITY_M_S2)  # Eq. (11): gravity only
    assert rec.control.m_c == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)  # Eq. (14)
    assert rec.allocation.achieved_force == pytest.approx(rec.control.f_c, rel=1e-9)
    assert max(outcome.signals) - min(outcome.signals) < 1e-12  # four equal rotors
    assert rec.dt_s == pytest.approx(0.005) and rec.t_s == 0.0 and rec.segment == 0 and rec.phase == "hover"
    assert math.isnan(rec.line_cross_m) and rec.line_heading_deg == 0.0  # no line segment


def test_segments_hand_over_at_their_durations_zero_length_ones_on_the_way(tmp_path):
    step = ControlStep(hover_mission(tmp_path, 0.5, 0.0, 0.25), load_airframe("quadrotor"))
    seen = {}
    for k in range(200):
        t = 10.0 + k * 0.005  # vehicle time need not start at 0
        outcome = step.update(t, at(t))
        for s in outcome.started:
            seen[s.name] = (round(s.t_s, 9), s.index, s.count)
        if isinstance(outcome, MissionDone):
            break
        assert isinstance(outcome, Command)
        assert outcome.record.segment == (0 if k < 100 else 2)
    assert seen == {"h0": (0.0, 0, 3), "h1": (0.5, 1, 3), "h2": (0.5, 2, 3)}
    assert k == 150 and outcome.t_s == pytest.approx(0.75)  # h2 ends 0.25 s after h0: no command for that state


def test_a_segments_gains_apply_while_it_flies_only(tmp_path):
    step = ControlStep(hover_mission(tmp_path, 0.1, 0.1, 0.1, gains={1: {"K_pp": 0.3}}), load_airframe("quadrotor"))
    kpp = []
    for k in range(60):
        if isinstance(step.update(k * 0.005, at(k * 0.005)), MissionDone):
            break
        kpp.append((step.sequence.index, step.controller.gains.K_pp))
    table3 = load_airframe("quadrotor").gains.K_pp
    assert set(kpp) == {(0, table3), (1, 0.3), (2, table3)}


def test_repeated_and_reordered_samples_are_stale_and_dt_counts_from_the_last_acted_on(tmp_path):
    step = ControlStep(hover_mission(tmp_path, 1.0), load_airframe("quadrotor"))
    answers = [step.update(t, at(t)) for t in (1.000, 1.005, 1.005, 1.002, 1.000, 1.012)]
    assert [type(a) for a in answers] == [Command, Command, Stale, Stale, Stale, Command]
    assert answers[2].last_time_s == 1.005 and answers[3].time_s == 1.002
    assert answers[5].record.dt_s == pytest.approx(0.007) and answers[5].record.t_s == pytest.approx(0.012)


def test_two_steps_of_one_mission_fly_alike(tmp_path):
    mission, airframe = hover_mission(tmp_path, 0.05, 0.05), load_airframe("quadrotor")
    a, b = ControlStep(mission, airframe), ControlStep(mission, airframe)
    state = State(p_i=(0.3, -0.2, -9.5), v_b=(0.5, 0.1, -0.2), q=fr.q_from_euler(0.1, -0.05, 0.2), time_s=0.0)
    for k in range(30):
        ra, rb = a.update(k * 0.005, at(k * 0.005, state)), b.update(k * 0.005, at(k * 0.005, state))
        assert type(ra) is type(rb) and getattr(ra, "signals", None) == getattr(rb, "signals", None)
    assert mission.segments[0].t_done is None and not hasattr(mission.segments[0], "ctx")  # the mission untouched


NAN = float("nan")


@pytest.mark.parametrize("field, value, words", [
    ("p_i", (0.0, NAN, -10.0), "state.p_i"), ("q", (NAN, 0.0, 0.0, 0.0), "state.q"),
    ("omega_b", (0.0, 0.0, math.inf), "state.omega_b"), ("v_b", (1e308, 1e308, 0.0), "overflow"),
    ("time_s", NAN, "state time"),
])
def test_a_non_finite_state_gives_the_safe_output(tmp_path, field, value, words):
    step = ControlStep(hover_mission(tmp_path, 1.0), load_airframe("quadrotor"))
    assert isinstance(step.update(0.0, AT_REST), Command)
    kw = {"p_i": AT_REST.p_i, "v_b": AT_REST.v_b, "q": AT_REST.q, "omega_b": AT_REST.omega_b, "time_s": 0.005}
    kw[field] = value
    bad = State(**kw)
    outcome = step.update(bad.time_s, bad)
    assert isinstance(outcome, NonFinite) and words in outcome.reason
    assert outcome.signals == (0.0, 0.0, 0.0, 0.0)  # motors at 0


@pytest.mark.parametrize("kind", ["quadrotor", "agile_fixed_wing"])
def test_a_non_finite_value_computed_from_a_finite_state_gives_the_safe_output(tmp_path, kind):
    """A state each of whose numbers is finite but whose speed squared overflows (the force controller's drag,
    Eq. 11): the controller or the allocation meets the inf, and the step answers with motors and surfaces at 0."""
    airframe = load_airframe(kind)
    mission = hover_mission(tmp_path, 1.0)
    step = ControlStep(mission, airframe)
    fast = State(p_i=(0.0, 0.0, -10.0), v_b=(1e160, 0.0, 0.0), time_s=0.0)
    outcome = step.update(0.0, fast)
    assert isinstance(outcome, NonFinite), outcome
    assert outcome.signals == (0.0,) * len(airframe.outputs)
