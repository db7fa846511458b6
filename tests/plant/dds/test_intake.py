"""The DDS face's setpoint intake on the real vehicle parts, without DDS: PX4's FunctionMotors value rules, the
offboard signal's timestamp rule, samples outside OFFBOARD ignored by reason, the thrust_and_torque level."""

from __future__ import annotations

import math

import pytest

from px4dds.types.messages import (ActuatorMotors, ActuatorServos8, OffboardControlMode, VehicleThrustSetpoint,
                                   VehicleTorqueSetpoint)

from mavio import InProcessLink
from plant.physics.model import Plant, PlantConfig
from plant.pixhawk.airframe import from_model
from plant.pixhawk.commander import Result
from plant.pixhawk.dds.intake import DdsIntake
from plant.pixhawk.dds.stats import DdsStats
from plant.pixhawk.estimator import TruthSample
from plant.pixhawk.vehicle import SoftwarePixhawk

NAN = math.nan


def vehicle(airframe="quadrotor", **params):
    plant = Plant(PlantConfig(airframe=airframe))
    af = from_model(plant.info)
    px = SoftwarePixhawk(airframe=af, output_names=plant.output_names, hil_link=InProcessLink.pair()[1],
                         home=(45.5, -73.6, 30.0), params=params, log=lambda s: None)
    px.estimator.push(TruthSample(0, 45.5, -73.6, 30.0, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    stats = DdsStats()
    intake = DdsIntake(airframe=af, output_names=plant.output_names, commander=px.commander, flight=px.flight,
                       params=px.params, stats=stats, on_level_change=lambda: None)
    return px, intake, stats


def motors(*values, reversible=0):
    return ActuatorMotors(timestamp=0, control=list(values) + [NAN] * (12 - len(values)),
                          reversible_flags=reversible)


def fly_offboard(px, intake, level="direct_actuator"):
    intake.offboard_mode(OffboardControlMode(timestamp=0, **{level: True}))
    assert px.commander.arm(0) is Result.ACCEPTED
    assert px.commander.select_mode("OFFBOARD", 0) is Result.ACCEPTED
    intake.entered_offboard()


def test_motor_values_follow_px4s_function_motors():
    px, intake, st = vehicle()
    fly_offboard(px, intake)
    assert px.flight.setpoint == [0.0] * 4  # entering OFFBOARD holds the last outputs (disarmed: 0)
    assert intake.motors(motors(NAN, -0.2, 1.3, 0.4)) is True  # grants a period
    assert px.flight.setpoint == [0.0, 0.0, 1.0, 0.4]  # NaN and negative: off (the plant's 0); >1: clamped
    assert (st.motor_values_off, st.motor_values_clamped, st.motors_applied) == (2, 1, 1)
    intake.motors(motors(-0.5, 0.0, 0.0, 0.0, reversible=0b1))  # reversible: -1..1 spans the output range
    assert px.flight.setpoint[0] == pytest.approx(0.25) and st.motors_reversible_flagged == 1
    px.params.set("THR_MDL_FAC", 0.5)  # relative thrust 0.5 x^2 + 0.5 x = 0.25 -> x = (sqrt(3) - 1) / 2
    intake.motors(motors(0.25, 0.25, 0.0, 1.0))
    assert px.flight.setpoint == pytest.approx([(math.sqrt(3) - 1) / 2] * 2 + [0.0, 1.0])


def test_samples_that_do_not_drive_the_outputs_are_ignored_by_reason():
    px, intake, st = vehicle()
    intake.motors(motors(0.5, 0.5, 0.5, 0.5))  # disarmed
    assert px.commander.arm(0) is Result.ACCEPTED
    intake.motors(motors(0.5, 0.5, 0.5, 0.5))  # armed in MANUAL: PX4's allocator owns the outputs
    intake.offboard_mode(OffboardControlMode(timestamp=0, thrust_and_torque=True))
    assert px.commander.select_mode("OFFBOARD", 0) is Result.ACCEPTED
    assert intake.motors(motors(0.5, 0.5, 0.5, 0.5)) is False  # thrust_and_torque: no grant either
    assert (st.motors_ignored_disarmed, st.motors_ignored_not_offboard, st.motors_ignored_allocation) == (1, 1, 1)
    assert st.motors_applied == 0 and px.flight.setpoint is None  # nothing reached the flight stack


def test_the_offboard_signal_takes_the_uxrce_timestamp_rule():
    """0: the time of arrival; otherwise min(timestamp, now); COM_OF_LOSS_T (1 s) then decides."""
    px, intake, st = vehicle()
    px.flight.tick(5_000_000)
    intake.offboard_mode(OffboardControlMode(timestamp=3_900_000, direct_actuator=True))  # 1.1 s old
    assert not px.commander.offboard_stream_ok(px.flight.now_us)
    intake.offboard_mode(OffboardControlMode(timestamp=9_000_000, direct_actuator=True))  # future: now
    assert px.commander.offboard_stream_ok(6_000_000) and not px.commander.offboard_stream_ok(6_000_001)
    intake.offboard_mode(OffboardControlMode(timestamp=0, position=False))  # no flag: no signal
    assert st.offboard_modes_no_flag == 1 and intake.kind == "direct_actuator"


def test_servos_and_the_fixed_wing():
    px, intake, st = vehicle("agile_fixed_wing")
    fly_offboard(px, intake)
    intake.servos(ActuatorServos8(control=[0.5, NAN, -1.5] + [NAN] * 5))
    intake.motors(motors(0.7))
    assert px.flight.setpoint == [0.7, 0.5, 0.0, -1.0]  # Motor1, Servo1..3: NaN neutral, clamped
    assert (st.servo_values_off, st.servo_values_clamped) == (1, 1)


def test_thrust_and_torque_runs_px4s_allocator_on_the_torque():
    px, intake, st = vehicle()
    fly_offboard(px, intake, "thrust_and_torque")
    intake.thrust(VehicleThrustSetpoint(xyz=[0.0, 0.0, -0.5]))
    assert intake.torque(VehicleTorqueSetpoint(xyz=[0.0, 0.0, 0.0])) is True
    assert px.flight.setpoint == pytest.approx([0.5] * 4)
    intake.torque(VehicleTorqueSetpoint(xyz=[NAN, 0.0, 0.0]))  # PX4 passes NaN on: every output off
    assert px.flight.setpoint == [0.0] * 4 and st.wrench_nonfinite == 1
    intake.thrust(VehicleThrustSetpoint(xyz=[0.0, 0.0, -1.0]))
    intake.torque(VehicleTorqueSetpoint(xyz=[0.5, 0.0, 0.0]))  # more than the rotors can give: clipped
    assert st.wrench_saturated == 1 and max(px.flight.setpoint) == 1.0


def test_an_estimator_reconfiguration_counts_as_a_reset():
    px, _, _ = vehicle()
    px.params.set("EST_YAW_SD", 3.0)  # VehicleOdometry.reset_counter: the estimate jumps
    px.params.set("MPC_LAND_SPEED", 1.0)  # not an estimator parameter
    assert px.estimator_resets == 1
