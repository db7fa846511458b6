"""The flight loop (runner/flight.py ``fly_mission``) in process, against the JSBSim plant behind a link without
sockets (plant_link.py): a mission flies to its end with one logged row per command, and each failsafe — a state
gap, the vehicle leaving OFFBOARD, a NaN, too long a flight — stops it with its reason; a NaN ends with the safe
output and never reaches the vehicle. The same failsafes over a real UDP socket: test_failsafes.py."""

from __future__ import annotations

import io
import math

import pytest

from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.control import State
from unicontrol_offboard.link.px4 import MAIN_POSCTL, pack_custom_mode
from unicontrol_offboard.missions.loader import load_mission
from unicontrol_offboard.runner.csvlog import FlightLog
from unicontrol_offboard.runner.flight import FlightAborted, StatusLine, fly_mission

from .helpers import write_mission
from .plant_link import PlantLink


@pytest.fixture
def flight(tmp_path):
    """(mission, airframe, link, log, status stream) for a quadrotor hover of ``duration_s`` from 5 m up."""
    made = []

    def make(duration_s: float = 1.0):
        mission = load_mission(write_mission(tmp_path / "m.toml", duration_s=duration_s))
        airframe = load_airframe(mission.airframe)
        link = PlantLink(airframe.name, mission.sil.initial)
        made.append(link)
        return mission, airframe, link, FlightLog(None, airframe.outputs), io.StringIO()

    yield make
    for link in made:
        link.close()


def after(t_s: float, then):
    """A link fault that begins once the vehicle time passes ``t_s`` (``then(state, link)``: what is answered)."""
    t0 = []

    def fault(state: State, link: PlantLink):
        t0.append(t0[0] if t0 else state.time_s)
        return then(state, link) if state.time_s - t0[0] > t_s else state

    return fault


def fly(mission, airframe, link, log, out, **kw):
    try:
        return fly_mission(link, mission, airframe, log, status=StatusLine(out), **kw), None
    except FlightAborted as exc:
        return exc.result, exc.reason


def test_a_mission_flies_to_its_end_one_row_per_command(flight):
    mission, airframe, link, log, out = flight(1.0)
    result, reason = fly(mission, airframe, link, log, out)
    assert reason is None and result.completed and result.abort_reason is None
    assert result.steps == len(log.rows) == len(link.sent) == 200  # 1 s at 200 Hz; none for the state that ends it
    assert link.states == 201
    assert result.sim_time_s == pytest.approx(0.995) and all(dt == pytest.approx(0.005) for dt in result.dt_s)
    arrays = log.arrays()
    assert [tuple(u) for u in arrays["u"]] == link.sent  # what was sent is what was logged
    assert float(max(abs(arrays["p_i"][:, 2] - arrays["p_ref"][:, 2]))) < 0.2  # it held its altitude
    assert "segment 1/1: hover (hover)" in out.getvalue()


def test_a_repeated_sample_is_not_answered(flight):
    mission, airframe, link, log, out = flight(0.5)
    link.fault = after(0.2, lambda state, link: state if link.states % 2 else
                       State(state.p_i, state.v_b, state.q, state.omega_b, state.time_s - 0.005))
    result, reason = fly(mission, airframe, link, log, out)
    assert reason is None and result.completed
    assert len(link.sent) == result.steps < link.states - 1  # the stale states got no command


def test_a_state_gap_stops_commanding(flight):
    mission, airframe, link, log, out = flight(5.0)
    link.fault = after(0.5, lambda state, link: None)
    result, reason = fly(mission, airframe, link, log, out)
    assert reason == "state stream gap: no new state for 100 ms" == result.abort_reason
    assert not result.completed and len(link.sent) == result.steps and 0.5 <= result.sim_time_s < 0.52


def test_leaving_offboard_stops_commanding_at_once(flight):
    mission, airframe, link, log, out = flight(5.0)

    def pilot_takes_over(state, link):
        link.vehicle.custom_mode = pack_custom_mode(MAIN_POSCTL)
        return state

    link.fault = after(0.5, pilot_takes_over)
    result, reason = fly(mission, airframe, link, log, out)
    assert reason == "the vehicle left OFFBOARD: now POSCTL"
    assert len(link.sent) == result.steps == len(log.rows)  # nothing sent for the state that saw it


def test_a_nan_state_ends_with_the_safe_output(flight):
    mission, airframe, link, log, out = flight(5.0)
    link.fault = after(0.5, lambda state, link: State((math.nan,) * 3, state.v_b, state.q, state.omega_b,
                                                      state.time_s))
    result, reason = fly(mission, airframe, link, log, out)
    assert reason.startswith("non-finite value: state.p_i contains a non-finite value")
    assert link.sent[-1] == (0.0, 0.0, 0.0, 0.0) and len(link.sent) == result.steps + 1
    assert any(max(u) > 0.0 for u in link.sent[:-1])  # it flew before (the safe output is the change)
    assert all(math.isfinite(u) for s in link.sent for u in s)
    assert len(log.rows) == result.steps  # the aborted step is not logged


def test_too_long_a_flight_is_stopped(flight):
    mission, airframe, link, log, out = flight(5.0)
    result, reason = fly(mission, airframe, link, log, out, max_sim_time_s=1.0)
    assert reason == "mission exceeded 1 s of flight" and 1.0 < result.sim_time_s <= 1.006
    assert len(log.rows) == result.steps  # the step past the limit was flown and logged, then the loop stopped
