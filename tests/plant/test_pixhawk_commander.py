"""The commander alone, without a protocol, a plant or a socket: PX4 v1.13's arming and offboard rules, each
COM_OBL_ACT, the hand-back to OFFBOARD, auto-disarm and termination, with the events a face turns into HEARTBEAT
and STATUSTEXT, in the order they happen."""

from __future__ import annotations

import pytest

from plant.pixhawk.commander import Commander, OffboardLost, Result, StatusChanged, Text
from plant.pixhawk.params import ParamStore

S = 1_000_000  # µs


def commander(in_air=False, ready=True, **params):
    c = Commander(ParamStore(params), preflight_ok=lambda: ready, in_air=in_air)
    events: list = []
    c.subscribe(events.append)
    return c, events


def texts(events):
    return [e.text for e in events if type(e) is Text]


def offboard(c, t_us):
    """Signal, select OFFBOARD and arm at ``t_us``."""
    c.offboard_signal(t_us)
    assert c.select_mode("OFFBOARD", t_us) is Result.ACCEPTED
    assert c.arm(t_us) is Result.ACCEPTED


def test_arming_refusals_name_their_reason():
    c, ev = commander(ready=False)
    assert c.arm(0) is Result.TEMPORARILY_REJECTED and texts(ev) == ["Arming denied: no estimate yet"]
    c, ev = commander()
    assert c.select_mode("OFFBOARD", 0) is Result.TEMPORARILY_REJECTED  # no setpoint stream yet
    assert texts(ev) == ["Switching to Offboard is currently not available"]
    assert c.select_mode("LAND", 0) is Result.ACCEPTED
    assert c.arm(0) is Result.TEMPORARILY_REJECTED and texts(ev)[-1] == "Arming denied: Land mode"
    assert c.select_mode("HOLD", 0) is Result.ACCEPTED
    ev.clear()
    assert c.arm(5) is Result.ACCEPTED and c.armed
    assert ev == [Text("Armed by command"), StatusChanged(nav_entry=True)]  # Hold starts from here
    assert c.select_mode("POSCTL", 5) is Result.TEMPORARILY_REJECTED  # needs RC, in flight
    assert c.select_mode("ACRO", 5) is Result.DENIED


def test_disarm_in_the_air_needs_force_and_on_the_ground_does_not():
    c, ev = commander(in_air=True)
    assert c.armed and c.mode == "HOLD"
    assert c.disarm() is Result.TEMPORARILY_REJECTED and texts(ev) == ["Disarming denied: not landed"]
    assert c.disarm(force=True) is Result.ACCEPTED and not c.armed
    c, ev = commander()
    c.offboard_signal(0)
    assert c.arm(0) is Result.ACCEPTED and c.disarm() is Result.ACCEPTED  # landed: no force needed


@pytest.mark.parametrize("act, mode, armed, lockdown, terminated", [
    (0, "LAND", True, False, False), (1, "HOLD", True, False, False), (2, "HOLD", True, False, False),
    (3, "HOLD", False, False, True), (4, "OFFBOARD", True, True, False)])
def test_each_offboard_loss_action(act, mode, armed, lockdown, terminated):
    c, ev = commander(COM_OBL_ACT=act)
    offboard(c, 0)
    c.tick(S)  # exactly COM_OF_LOSS_T: not yet lost
    assert not c.failsafe and c.mode == "OFFBOARD"
    ev.clear()
    c.tick(S + 5000)
    lost = [e for e in ev if type(e) is OffboardLost]
    what = ("Land", "Hold", "Hold", "Terminate", "Lockdown")[act]
    assert lost == [OffboardLost(pytest.approx(1.005), what)] and ev[0] == lost[0]  # counted before announced
    assert texts(ev)[0].startswith("Failsafe: no offboard (gap 1.005s)")
    assert (c.mode, c.armed, c.lockdown, c.terminated, c.offboard_selected) == (mode, armed, lockdown, terminated, True)
    assert c.outputs_off == (act in (3, 4))
    assert any(type(e) is StatusChanged for e in ev)  # a HEARTBEAT goes out at once
    c.offboard_signal(S + 10_000)  # setpoints again
    c.tick(S + 10_000)
    if act == 3:
        assert c.terminated and not c.armed and c.arm(S + 10_000) is Result.TEMPORARILY_REJECTED
        assert texts(ev)[-1] == "Arming denied: flight terminated"
    else:
        assert c.mode == "OFFBOARD" and not c.failsafe and not c.lockdown
        assert "Failsafe mode deactivated" in texts(ev)


def test_disabled_keeps_offboard_and_another_mode_ends_it():
    c, ev = commander(COM_OBL_ACT=-1)
    offboard(c, 0)
    c.tick(10 * S)
    assert c.mode == "OFFBOARD" and not c.failsafe and not any(type(e) is OffboardLost for e in ev)
    c, ev = commander()
    offboard(c, 0)
    assert c.select_mode("HOLD", 0) is Result.ACCEPTED and not c.offboard_selected
    c.tick(10 * S)
    assert c.mode == "HOLD" and not c.failsafe


def test_auto_disarm_after_landing_and_without_takeoff():
    c, ev = commander(COM_DISARM_PRFLT=0.5)
    c.offboard_signal(0)
    c.arm(0)
    c.land_detected(400_000, True)
    assert c.armed
    c.land_detected(500_000, True)
    assert not c.armed and texts(ev)[-2:] == ["No takeoff within 0.5 s of arming", "Disarmed by auto preflight disarming"]
    c, ev = commander(in_air=True)  # taken off: COM_DISARM_LAND (2 s) after touching down
    c.land_detected(0, False)
    c.land_detected(1 * S, True)
    c.land_detected(2 * S, False)  # bounced: the time starts over
    c.land_detected(3 * S, True)
    c.land_detected(4 * S + 999_999, True)
    assert c.armed
    c.land_detected(5 * S, True)
    assert not c.armed and texts(ev)[-2:] == ["Landing detected", "Disarmed by auto disarm on land"]


def test_events_of_a_mode_change_and_of_no_change():
    c, ev = commander(in_air=True)
    assert c.select_mode("HOLD", 0) is Result.ACCEPTED and ev == []  # flown already: nothing to announce
    assert c.select_mode("LAND", 0) is Result.ACCEPTED and ev == [StatusChanged(nav_entry=True)]
    ev.clear()
    c.terminate()
    assert ev == [Text("Flight termination", "critical"), Text("Disarmed by termination"), StatusChanged()]


def test_the_loss_action_comes_from_the_rule_the_commander_is_given():
    """Another PX4 reads another parameter for it (v1.16: COM_OBL_RC_ACT): the rule is the commander's input."""
    c = Commander(ParamStore({"COM_OBL_ACT": 0}), preflight_ok=lambda: True, loss_action=lambda p: "Hold")
    offboard(c, 0)
    c.tick(2 * S)
    assert c.failsafe and c.mode == "HOLD"
    c = Commander(ParamStore(), preflight_ok=lambda: True, loss_action=lambda p: None)
    offboard(c, 0)
    c.tick(2 * S)
    assert not c.failsafe and c.mode == "OFFBOARD"
