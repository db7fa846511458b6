"""What the software Pixhawk's DDS face received and what it did with it: counters only (bad input is counted and
dropped, never fatal). They go out in the command line's ``STATS`` line under ``dds``."""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass
class DdsStats:
    # in
    offboard_modes: int = 0  # OffboardControlMode samples
    offboard_modes_no_flag: int = 0  # ... with no flag set: no offboard signal (offboardCheck.cpp)
    offboard_unsupported_flag: int = 0  # position / velocity / ... offboard: no controller for it here
    motors: int = 0  # ActuatorMotors samples
    motors_applied: int = 0  # flown (armed, OFFBOARD, direct_actuator)
    motors_ignored_disarmed: int = 0
    motors_ignored_not_offboard: int = 0  # another mode is flown (PX4's allocator owns the outputs)
    motors_ignored_allocation: int = 0  # OFFBOARD, but the latest OffboardControlMode is not direct_actuator
    motor_values_off: int = 0  # NaN, or negative on a non-reversible motor: output off (PX4 FunctionMotors)
    motor_values_clamped: int = 0  # above 1 (the output driver's maximum)
    motors_reversible_flagged: int = 0  # samples with reversible_flags set on one of our motors
    servos: int = 0
    servos_applied: int = 0
    servos_ignored: int = 0
    servo_values_off: int = 0  # NaN: the servo's disarmed (neutral) value
    servo_values_clamped: int = 0
    thrust_setpoints: int = 0
    torque_setpoints: int = 0
    wrench_applied: int = 0  # allocations flown (armed, OFFBOARD, thrust_and_torque)
    wrench_ignored: int = 0
    wrench_nonfinite: int = 0  # NaN / inf in thrust or torque: PX4 passes it to the outputs (all off)
    wrench_saturated: int = 0  # allocations that could not produce the whole wrench (clipped)
    commands: int = 0
    commands_wrong_target: int = 0  # not for system/component 1/1 (nor broadcast): no ack, as PX4
    commands_unsupported: int = 0
    invalid_samples: int = 0  # a writer went away (no data)
    # out
    odometry_out: int = 0
    status_out: int = 0
    control_mode_out: int = 0
    land_detected_out: int = 0
    acks_out: int = 0
    # lockstep
    grants: int = 0  # samples that advanced lockstep time

    def as_dict(self) -> dict:
        return asdict(self)
