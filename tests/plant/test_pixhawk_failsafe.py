"""The software Pixhawk's offboard-loss failsafe and auto-disarm as PX4 v1.13's commander has them: the failsafe
(COM_OBL_ACT, no RC) flies its mode while OFFBOARD stays selected, and hands back to OFFBOARD when setpoints
return; Lockdown keeps the vehicle armed with its outputs off; Disabled keeps the last setpoint; a vehicle
armed and never taken off disarms after COM_DISARM_PRFLT, one that landed after COM_DISARM_LAND, in any mode.

Lockstep throughout, so every time below is simulation time. An offboard gap is made by MAV_FWDEXTSP = 0: the
actuator messages still advance the clock but are dropped, so the vehicle sees no setpoints (as when the
offboard computer stops sending), and MAV_FWDEXTSP = 1 brings them back."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from tests.plant.pixhawk_steps import (CUSTOM, LAND, arm_offboard, engage, f2i, i2f, lockstep_vehicle, set_streams,
                                      tick)

M = mavlink
OFFBOARD = 6 << 16
HOVER = [0.5] * 4  # a little above the quadrotor's hover throttle (~42 %)


def _set(c, name: str, value: int) -> None:
    """An INT32 parameter, bytewise as PX4 encodes them; returns once the vehicle reports the new value."""
    c.send(M.MAVLink_param_set_message(1, 1, name.encode(), i2f(value), M.MAV_PARAM_TYPE_INT32))
    assert c.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == name and f2i(m.param_value) == value) is not None


def _fly_offboard(c, ticks=200):
    """Arm, OFFBOARD, climb at HOVER for ``ticks`` periods of 5 ms; returns the last ODOMETRY."""
    arm_offboard(c)
    for _ in range(ticks):
        od = tick(c, HOVER)
    return od


def _gap(c, loop, ticks):
    """``ticks`` periods the vehicle does not take (MAV_FWDEXTSP = 0), then forwarded again."""
    _set(c, "MAV_FWDEXTSP", 0)
    for _ in range(ticks):
        tick(c, HOVER)
    _set(c, "MAV_FWDEXTSP", 1)


def test_the_failsafe_lands_while_offboard_stays_selected_and_setpoints_hand_it_back():
    # wait_s 5: the Land HEARTBEAT awaited below is the wall-clock keep-alive (up to 1 s away; the failsafe's own
    # one went by among the ODOMETRYs); the default 0.5 s would fall back to real time meanwhile, and the ODOMETRYs
    # queued then would answer the ticks that follow before the vehicle had taken them
    with lockstep_vehicle(wait_s=5.0) as (c, loop, logs):
        od = _fly_offboard(c)
        assert -od.z > 0.3 and loop.px.mode_name() == "OFFBOARD"
        _gap(c, loop, 160)  # 0.8 s < COM_OF_LOSS_T = 1 s: nothing happens
        assert loop.px.stats.failsafes == 0 and loop.px.mode_name() == "OFFBOARD"
        tick(c, HOVER)
        _gap(c, loop, 240)  # 1.2 s: lost
        px = loop.px
        assert px.stats.failsafes == 1 and px.commander.failsafe and 1.0 < px.stats.last_offboard_gap_s <= 1.01
        assert px.mode_name() == "LAND" and px.commander.offboard_selected and px.armed  # COM_OBL_ACT 0 = Land
        assert c.saw_text("Failsafe: no offboard") and c.recv("HEARTBEAT", 5.0, cond=lambda h: h.custom_mode == LAND)
        for _ in range(3):  # setpoints again: back in OFFBOARD by itself, as PX4 v1.13 does
            tick(c, HOVER)
        assert px.mode_name() == "OFFBOARD" and not px.commander.failsafe and px.stats.failsafes == 1
        assert c.saw_text("Failsafe mode deactivated")
        assert c.recv("HEARTBEAT", 5.0, cond=lambda h: h.custom_mode == OFFBOARD) is not None
        # selecting another mode ends OFFBOARD: a later gap is no offboard loss
        assert c.command(M.MAV_CMD_DO_SET_MODE, CUSTOM, 4, 3).result == M.MAV_RESULT_ACCEPTED
        assert not px.commander.offboard_selected
        _gap(c, loop, 240)
        assert px.stats.failsafes == 1 and px.mode_name() == "HOLD"


def test_lockdown_keeps_it_armed_with_the_outputs_off_and_disabled_keeps_the_last_setpoint():
    with lockstep_vehicle(params={"COM_OBL_ACT": 4}) as (c, loop, logs):
        _fly_offboard(c, 100)
        _gap(c, loop, 240)
        px = loop.px
        assert px.commander.failsafe and px.commander.lockdown and px.armed and px.mode_name() == "OFFBOARD"
        _set(c, "MAV_FWDEXTSP", 0)  # still no setpoints for a moment: outputs off
        tick(c, HOVER)
        assert px.flight.outputs == [0.0] * 4 and c.saw_text("Lockdown")
        _set(c, "MAV_FWDEXTSP", 1)
        tick(c, HOVER)
        tick(c, HOVER)
        assert not px.commander.lockdown and px.flight.outputs == HOVER  # setpoints again: flying on them
    with lockstep_vehicle(params={"COM_OBL_ACT": -1}) as (c, loop, logs):
        _fly_offboard(c, 100)
        _gap(c, loop, 300)
        px = loop.px
        assert px.stats.failsafes == 0 and px.mode_name() == "OFFBOARD" and px.flight.outputs == HOVER


def test_armed_but_never_taken_off_disarms_after_com_disarm_prflt():
    with lockstep_vehicle(params={"COM_DISARM_PRFLT": 0.5}) as (c, loop, logs):
        set_streams(c, 200)
        engage(c)
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        for k in range(200):  # motors idle on the ground (MANUAL: the setpoints only drive the clock)
            tick(c, [0.0] * 4)
            if not loop.px.armed:
                break
        assert not loop.px.armed and 0.5 <= k * 0.005 <= 0.6
        assert c.saw_text("No takeoff within 0.5 s of arming")
    with lockstep_vehicle(params={"COM_DISARM_PRFLT": -1.0}) as (c, loop, logs):
        set_streams(c, 200)
        engage(c)
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        for _ in range(300):
            tick(c, [0.0] * 4)
        assert loop.px.armed  # disabled


def test_landing_in_offboard_disarms_after_com_disarm_land():
    with lockstep_vehicle() as (c, loop, logs):
        od = _fly_offboard(c, 200)
        assert -od.z > 0.3
        for k in range(2000):  # motors off in OFFBOARD: it falls, lands, and 2 s later disarms
            tick(c, [0.0] * 4)
            if not loop.px.armed:
                break
        assert not loop.px.armed and loop.px.mode_name() == "OFFBOARD" and loop.px.stats.failsafes == 0
        assert c.saw_text("Landing detected") and 2.0 < k * 0.005 < 4.0
