"""PX4 v1.14+ rules of the DDS vehicle, without DDS: the commander's COM_OBL_RC_ACT offboard-loss actions and
mode changes while disarmed, the VehicleStatus / VehicleControlMode fields, and VehicleCommand → ack results."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from px4dds.types.constants import CmdResult, NavState, VehicleCmd

from plant.pixhawk.commander import Commander, Result, loss_action_v1_16
from plant.pixhawk.dds.commands import DdsCommands
from plant.pixhawk.dds.stats import DdsStats
from plant.pixhawk.dds.status import control_mode_fields, nav_state, offboard_kind, status_fields
from plant.pixhawk.params import ParamStore

S = 1_000_000


def v1_16(**params):
    return Commander(ParamStore(params), preflight_ok=lambda: True, loss_action=loss_action_v1_16,
                     any_mode_disarmed=True)


@pytest.mark.parametrize("act, mode, armed", [(0, "HOLD", True), (3, "HOLD", True), (4, "LAND", True),
                                              (5, "HOLD", True), (7, "HOLD", False)])
def test_offboard_loss_flies_com_obl_rc_act(act, mode, armed):
    c = v1_16(COM_OBL_RC_ACT=act)
    c.offboard_signal(0)
    assert c.arm(0) is Result.ACCEPTED and c.select_mode("OFFBOARD", 0) is Result.ACCEPTED
    c.tick(S)
    assert c.mode == "OFFBOARD"  # a gap of exactly COM_OF_LOSS_T is not a loss yet
    c.tick(S + 1)
    assert c.armed is armed and (not armed or (c.mode == mode and c.failsafe))


def test_terminate_action_and_modes_while_disarmed():
    c = v1_16(COM_OBL_RC_ACT=6)
    assert c.select_mode("OFFBOARD", 0) is Result.ACCEPTED  # disarmed: any mode (UserModeIntention)
    assert c.arm(0) is Result.TEMPORARILY_REJECTED  # ... but arming checks OFFBOARD's signal
    c.offboard_signal(0)
    assert c.arm(0) is Result.ACCEPTED
    c.tick(2 * S)
    assert c.terminated and not c.armed
    assert c.select_mode("HOLD", 3 * S) is Result.TEMPORARILY_REJECTED  # never out of termination
    assert c.select_mode("FOO", 3 * S) is Result.DENIED


def test_control_mode_follows_the_offboard_level():
    c = v1_16()
    c.offboard_signal(0)
    c.arm(0)
    c.select_mode("OFFBOARD", 0)
    direct = control_mode_fields(c, "direct_actuator", rotary_wing=True)
    assert direct["flag_control_offboard_enabled"] and not direct["flag_control_allocation_enabled"]
    assert not any(v for k, v in direct.items() if k.startswith("flag_control_") and k != "flag_control_offboard_enabled")
    assert control_mode_fields(c, "thrust_and_torque", True)["flag_control_allocation_enabled"]
    c.select_mode("HOLD", 0)
    hold = control_mode_fields(c, "direct_actuator", True)
    assert hold["flag_control_auto_enabled"] and hold["flag_control_allocation_enabled"]
    assert hold["flag_multicopter_position_control_enabled"] and hold["source_id"] == NavState.AUTO_LOITER
    c.terminate()
    assert nav_state(c) == NavState.TERMINATION
    assert [k for k, v in control_mode_fields(c, None, True).items() if v is True] == ["flag_control_termination_enabled"]


def test_offboard_kind_takes_px4s_precedence():
    ocm = SimpleNamespace(position=False, velocity=True, body_rate=True, direct_actuator=True)
    assert offboard_kind(ocm) == "velocity"
    assert offboard_kind(SimpleNamespace(actuator=True)) == "thrust_and_torque"  # v1.14's single flag
    assert offboard_kind(SimpleNamespace(direct_actuator=False)) is None


def test_status_fields_say_what_is_flown_and_what_was_selected():
    c = v1_16()
    c.offboard_signal(0)
    c.arm(0)
    c.select_mode("OFFBOARD", 0)
    c.tick(2 * S)  # loss: Hold flown, OFFBOARD still selected
    f = status_fields(c, now_us=2 * S, vehicle_type=1, system_type=2, system_id=1, preflight_ok=True,
                      nav_since_us=0, armed_since_us=0, takeoff_us=0)
    assert (f["nav_state"], f["nav_state_user_intention"], f["arming_state"], f["failsafe"]) == (4, 14, 2, True)
    assert not f["can_set_nav_states_mask"] & (1 << NavState.OFFBOARD)  # no fresh signal


def commands():
    c = v1_16()
    acks, st = [], DdsStats()
    clock = SimpleNamespace(now_us=0)
    h = DdsCommands(commander=c, clock=clock, ack=lambda *a: acks.append(a), stats=st, system_id=1,
                    log=lambda s: None)

    def send(command, *p, target=(1, 1)):
        p = [float(x) for x in p] + [0.0] * (7 - len(p))
        h.handle(SimpleNamespace(command=command, param1=p[0], param2=p[1], param3=p[2], target_system=target[0],
                                 target_component=target[1], source_system=245, source_component=191))
        return acks[-1][1] if acks and acks[-1][0] == command else None
    return c, send, acks, st


def test_commands_are_acked_as_commander_does():
    c, send, acks, st = commands()
    assert send(VehicleCmd.DO_FLIGHTTERMINATION, 1) == CmdResult.DENIED  # disarmed
    assert send(VehicleCmd.COMPONENT_ARM_DISARM, math.nan) == CmdResult.UNSUPPORTED
    assert send(VehicleCmd.DO_SET_MODE, 1, 4, 4) == CmdResult.DENIED  # AUTO.MISSION: not flown here
    assert send(VehicleCmd.DO_SET_MODE, 0, 6, 0) == CmdResult.DENIED  # no custom-mode flag
    assert send(VehicleCmd.SET_NAV_STATE, NavState.AUTO_LAND) == CmdResult.ACCEPTED and c.mode == "LAND"
    assert send(VehicleCmd.SET_NAV_STATE, 99) == CmdResult.TEMPORARILY_REJECTED
    assert send(VehicleCmd.COMPONENT_ARM_DISARM, 1, target=(1, 2)) is None  # another component: no ack
    assert send(VehicleCmd.COMPONENT_ARM_DISARM, 1, target=(0, 0)) == CmdResult.TEMPORARILY_REJECTED  # Land
    assert send(VehicleCmd.DO_SET_MODE, 1, 4, 3) == CmdResult.ACCEPTED
    assert send(VehicleCmd.COMPONENT_ARM_DISARM, 1) == CmdResult.ACCEPTED
    assert send(VehicleCmd.DO_FLIGHTTERMINATION, 0.2) == CmdResult.DENIED
    assert send(VehicleCmd.DO_FLIGHTTERMINATION, 1) == CmdResult.ACCEPTED and c.terminated
    assert all(a[2:] == (245, 191) for a in acks) and len(acks) == st.commands == 11
    assert st.commands_wrong_target == 1
