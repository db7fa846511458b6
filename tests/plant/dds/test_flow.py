"""The DDS face against a scripted offboard process (two processes, real Cyclone participants on loopback):
arming, OFFBOARD and its ACKs, the offboard rules and failsafes of PX4 v1.16's commander, ActuatorMotors outside
OFFBOARD, NaN and negative motors, commands not for us, the thrust_and_torque level, the STATS counters."""

from __future__ import annotations

import math

import pytest

from px4dds.discovery import wait_for_vehicle
from px4dds.types.constants import ArmingState, CmdResult, NavState, VehicleCmd

from tests.plant.dds.peer import NAN, OffboardPeer, dds_plant, stop

ARM, MODE = VehicleCmd.COMPONENT_ARM_DISARM, VehicleCmd.DO_SET_MODE
OFFBOARD, HOLD = (1, 6, 0), (1, 4, 3)


def _arm_and_refusals(peer):
    peer.stream_ocm = False  # no OffboardControlMode yet
    peer.steps(3)  # lockstep engaged, disarmed: these motors are ignored (counted)
    assert peer.status().arming_state == ArmingState.DISARMED
    assert peer.command(ARM, 1).result == CmdResult.ACCEPTED
    assert peer.status().arming_state == ArmingState.ARMED
    # armed, no OffboardControlMode ever: OFFBOARD cannot run (offboardCheck.cpp) -> TEMPORARILY_REJECTED
    peer.steps(2)
    assert peer.command(MODE, *OFFBOARD).result == CmdResult.TEMPORARILY_REJECTED
    assert peer.status().nav_state == NavState.MANUAL


def _enter_offboard(peer):
    peer.stream_ocm = True
    peer.steps(220)  # 1.1 s of vehicle time of OffboardControlMode + ActuatorMotors (ignored: MANUAL)
    assert peer.command(MODE, *OFFBOARD).result == CmdResult.ACCEPTED
    st = peer.status()
    assert st.nav_state == NavState.OFFBOARD and st.arming_state == ArmingState.ARMED and not st.failsafe
    assert peer.latest("vehicle_control_mode").flag_control_allocation_enabled is False
    z0 = peer.last_odometry.position[2]
    odo = peer.steps(200, (0.62,) * 4)[-1]  # 1 s of climb on direct actuators
    assert odo.position[2] < z0 - 0.5 and odo.velocity[2] < -0.5  # NED: up is negative
    assert odo.pose_frame == 1 and odo.velocity_frame == 1 and odo.timestamp - odo.timestamp_sample == 5000
    tilt, yaw = math.radians(0.5) ** 2, math.radians(2.0) ** 2  # the estimate's configured sigmas, squared
    assert odo.position_variance == pytest.approx([0.25, 0.25, 0.09]) and odo.reset_counter == 0
    assert odo.orientation_variance == pytest.approx([tilt, tilt, yaw]) and abs(sum(x * x for x in odo.q) - 1) < 1e-6
    peer.steps(2, (NAN, -0.5, 0.62, 0.62))  # two motors off (NaN; negative on a non-reversible motor)


def _offboard_loss_and_return(peer):
    peer.stream_ocm = False  # ActuatorMotors go on (lockstep), OffboardControlMode stops
    peer.steps(190, (0.5,) * 4)
    assert peer.status().nav_state == NavState.OFFBOARD  # 0.95 s: COM_OF_LOSS_T is 1 s
    peer.steps(20, (0.5,) * 4)
    st = peer.status()
    # COM_OBL_RC_ACT 0 (Position) needs RC: the fallback is Return, flown as Hold here
    assert st.failsafe and st.nav_state == NavState.AUTO_LOITER
    assert st.nav_state_user_intention == NavState.OFFBOARD
    peer.stream_ocm = True
    peer.steps(2, (0.5,) * 4)
    st = peer.status()
    assert st.nav_state == NavState.OFFBOARD and not st.failsafe  # the failsafe clears with the stream


def _wrench_level_and_leaving(peer):
    peer.level = "thrust_and_torque"
    odo = peer.steps(40, thrust=(0.0, 0.0, -0.5), torque=(0.0, 0.0, 0.0))[-1]  # lockstep by VehicleTorqueSetpoint
    assert peer.latest("vehicle_control_mode").flag_control_allocation_enabled is True
    for _ in range(3):  # ActuatorMotors at the thrust_and_torque level: ignored (the allocator owns the outputs)
        peer.w["actuator_motors"].write(peer.idl("actuator_motors")(timestamp=0, control=[0.9] * 4 + [NAN] * 8))
        peer.step(thrust=(0.0, 0.0, -0.5), torque=(0.0, 0.0, 0.0))  # ... and grant no period: the torque does
    peer.level = "direct_actuator"
    assert peer.command(MODE, *HOLD).result == CmdResult.ACCEPTED  # the vehicle leaves OFFBOARD
    assert peer.status().nav_state == NavState.AUTO_LOITER
    peer.steps(5, (0.9,) * 4)  # ignored: Hold flies


def _other_commands(peer):
    """(A step after each: the plant falls back to real time after 0.5 s of wall time without a period.)"""
    assert peer.command(ARM, 1, target=(7, 1), timeout_s=0.15) is None  # not for us: no answer
    peer.step((0.5,) * 4)
    assert peer.command(512, 33).result == CmdResult.UNSUPPORTED
    peer.step((0.5,) * 4)
    assert peer.command(ARM, 2).result == CmdResult.UNSUPPORTED  # lround(param1) neither 0 nor 1
    peer.step((0.5,) * 4)
    assert peer.command(ARM, 0).result == CmdResult.TEMPORARILY_REJECTED  # in the air, not forced
    peer.step((0.5,) * 4)
    assert peer.command(VehicleCmd.NAV_LAND).result == CmdResult.ACCEPTED
    assert peer.status().nav_state == NavState.AUTO_LAND


def test_arm_offboard_failsafe_and_counters():
    with dds_plant(namespace="uav_3") as (proc, ready):
        assert ready["dds_namespace"] == "uav_3" and ready["px4"] == "1.16"
        peer = OffboardPeer(int(ready["dds_domain"]), "1.16", "uav_3")
        det = wait_for_vehicle(peer.participant, peer.ms, "uav_3", timeout_s=10.0)
        assert det.ok and det.message_set.name == "1.16"
        peer.first_odometry()
        _arm_and_refusals(peer)
        _enter_offboard(peer)
        _offboard_loss_and_return(peer)
        _wrench_level_and_leaving(peer)
        _other_commands(peer)
        stats = stop(proc)
    dds = stats["dds"]
    assert dds["motors_ignored_disarmed"] == 3
    assert 2 + 220 + 9 < dds["motors_ignored_not_offboard"] < 2 + 220 + 9 + 20  # + those after the loss
    assert dds["motors_ignored_allocation"] == 3
    assert dds["motor_values_off"] == 4
    assert dds["wrench_applied"] == 43 and dds["torque_setpoints"] == 43
    assert dds["commands_wrong_target"] == 1 and dds["commands"] == dds["acks_out"] == len(peer.acks)
    assert dds["grants"] == peer.k and stats["lockstep_fallbacks"] == 0
    assert stats["failsafes"] == 1
