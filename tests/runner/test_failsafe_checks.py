"""The flight loop's failsafe checks (runner/failsafes.py) one at a time, on the link's own vehicle status
(link/px4.py ``VehicleStatus``, as HEARTBEATs fill it): each gives the abort reason, or None while all is well.
The loop's reaction to them is tests/runner/test_flight_loop.py's (in process) and test_failsafes.py's (over
a real UDP socket)."""

from __future__ import annotations

import pytest
from pymavlink.dialects.v20 import common as mavlink

from unicontrol_offboard.link.px4 import MAIN_AUTO, MAIN_OFFBOARD, MAIN_POSCTL, VehicleStatus, pack_custom_mode
from unicontrol_offboard.runner.failsafes import in_offboard, left_offboard, non_finite, over_time, state_gap

ARMED = mavlink.MAV_MODE_FLAG_SAFETY_ARMED | mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED


def vehicle(main: int, sub: int = 0, armed: bool = True) -> VehicleStatus:
    return VehicleStatus(system_id=1, component_id=1, base_mode=ARMED if armed else 0,
                         custom_mode=pack_custom_mode(main, sub))


def test_armed_in_offboard_flies_on():
    v = vehicle(MAIN_OFFBOARD)
    assert in_offboard(v) and left_offboard(v) is None


@pytest.mark.parametrize("v, reason", [
    (vehicle(MAIN_POSCTL), "the vehicle left OFFBOARD: now POSCTL"),  # a pilot took over
    (vehicle(MAIN_AUTO, 3), "the vehicle left OFFBOARD: now AUTO.LOITER"),  # its own failsafe: Hold
    (vehicle(MAIN_OFFBOARD, armed=False), "the vehicle left OFFBOARD: now OFFBOARD, disarmed"),
    (vehicle(MAIN_POSCTL, armed=False), "the vehicle left OFFBOARD: now POSCTL, disarmed"),
])
def test_leaving_offboard_or_disarming_stops_the_flight(v, reason):
    assert left_offboard(v) == reason


def test_a_state_gap_names_the_timeout():
    assert state_gap(None, 0.1) == "state stream gap: no new state for 100 ms"
    assert state_gap(None, 0.025) == "state stream gap: no new state for 25 ms"
    assert state_gap(object(), 0.1) is None  # any event: a new state arrived in time


def test_over_time_only_past_the_limit():
    assert over_time(600.0, 600.0) is None and over_time(599.9, 600.0) is None
    assert over_time(600.005, 600.0) == "mission exceeded 600 s of flight"


def test_non_finite_names_where():
    assert non_finite("state.p_i contains a non-finite value: (nan, 0.0, 0.0)") == \
        "non-finite value: state.p_i contains a non-finite value: (nan, 0.0, 0.0)"
